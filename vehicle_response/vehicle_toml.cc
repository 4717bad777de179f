// Reading a vehicle file (format in docs/vehicles.md).
#include <cmath>
#include <fstream>
#include <optional>
#include <set>
#include <span>
#include <sstream>

#include <toml++/toml.h>

#include "core/artefact.h"
#include "core/error.h"
#include "core/physical_ranges.h"
#include "core/toml_reader.h"
#include "vehicle_response/vehicle.h"

namespace trackride::vehicle_response {
namespace {

// The physical range of a parameter: wide enough for any rail vehicle and
// for the idealisations the catalogue uses (a rigid spring of 1e15 N/m), narrow enough that a
// slip of units or of exponent (a mass of 1e300 kg) is refused before it reaches the solver.
// Only the vehicle file states these quantities, so their ranges live here rather than in
// core/physical_ranges.h, whose type they share.
struct Range {
  PhysicalRange bounds;
  const char* what;  // with its unit

  std::string Text() const { return std::string(what) + " in " + bounds.Text(); }
};
constexpr Range kMass{{.min = 1e-2, .max = 1e6}, "a mass in kg"};
constexpr Range kInertia{{.min = 0, .max = 1e8}, "an inertia in kg m2"};
constexpr Range kDistance{{.min = 0, .max = 200}, "a distance along the vehicle in m"};
constexpr Range kOffset{{.min = -100, .max = 100}, "a position on the body in m"};
constexpr Range kStiffness{{.min = 0, .max = 1e16}, "a stiffness in N/m (N m/rad for a rotation)"};
constexpr Range kDamping{{.min = 0, .max = 1e12}, "a damping coefficient in N s/m (N m s/rad)"};
constexpr Range kInertance{{.min = 0, .max = 1e8}, "an inertance in kg (kg m2)"};
constexpr Range kLoad{{.min = 0, .max = 1e7, .min_open = true}, "a load in N"};
constexpr Range kWheelLoad{{.min = 0, .max = 1e7}, "a load in N"};
constexpr Range kCreepCoefficient{{.min = 0, .max = 1e10}, "a creep coefficient in N"};
constexpr Range kCreepFactor{{.min = 0, .max = 10, .min_open = true}, "a factor on the creep rule"};
constexpr Range kConicity{{.min = 0, .max = 1}, "an effective conicity"};
constexpr Range kRadius{{.min = 0, .max = 2, .min_open = true}, "a wheel radius or semi-gauge in m"};
constexpr Range kClearance{{.min = 0, .max = 0.1}, "a flange clearance in m"};
constexpr Range kFrequency{{.min = 0, .max = 1000, .min_open = true}, "a frequency in Hz"};
constexpr Range kForceMass{{.min = 0, .max = 1e6}, "a mass in kg"};
// A model beyond these is no rail vehicle, and its eigen-solution would take minutes.
constexpr std::size_t kMaxBodies = 50;
constexpr std::size_t kMaxParts = 500;  // inputs, elements, wheelsets, outputs each

// The vehicle file's wording, on the shared layer (core/toml_reader.h), which locates each error
// and checks each table's keys: a missing key is "missing; expected X", a value out of its range
// "got V; expected X in [lo, hi]".

// A string; `fallback` if the key is absent (required if there is none). An empty string is a
// value: a part's name is checked for it where it is claimed.
std::string Text(const TomlTable& t, const std::string& key,
                 std::optional<std::string> fallback = std::nullopt) {
  const toml::node* n = t.Get(key);
  if (n == nullptr) {
    if (fallback) return *fallback;
    throw t.Error(key, "missing; expected a string");
  }
  if (!n->is_string()) throw t.Error(key, "expected a string");
  std::string v = n->as_string()->get();
  if (HasControl(v))
    throw t.Error(key, "expected a string without control characters, got \"" + v + "\"");
  return v;
}

// A finite number (integer or float) within `range`; `fallback` if the key is absent.
double Quantity(const TomlTable& t, const std::string& key, std::optional<double> fallback,
                const Range& range) {
  const toml::node* n = t.Get(key);
  const std::string expected = "expected " + range.Text();
  if (n == nullptr) {
    if (fallback) return *fallback;
    throw t.Error(key, "missing; " + expected);
  }
  std::string text;
  const std::optional<double> v = TomlNumber(*n, text);
  if (!v) throw t.Error(key, expected);
  if (!range.bounds.Contains(*v)) throw t.Error(key, "got " + text + "; " + expected);
  return *v;
}

// The array of tables `key` of the file's root, nullptr if it is absent and not `required`.
const toml::array* Parts(const TomlTable& root, const std::string& key, bool required) {
  const toml::node* n = root.Get(key);
  if (n == nullptr) {
    if (required) throw root.Error(key, "missing; expected at least one [[" + key + "]] table");
    return nullptr;
  }
  if (!n->is_array_of_tables())
    throw root.Error(key, "expected an array of tables [[" + key + "]]");
  const std::size_t cap = key == "body" ? kMaxBodies : kMaxParts;
  if (n->as_array()->size() > cap) {
    throw root.Error(key, "expected at most " + std::to_string(cap) + " [[" + key +
                              "]] tables, found " + std::to_string(n->as_array()->size()));
  }
  return n->as_array();
}

int Line(const TomlTable& t) { return static_cast<int>(t.table().source().begin.line); }

Endpoint ReadEndpoint(const TomlTable& t, const std::string& side) {
  Endpoint e;
  e.target = Text(t, side);
  e.x_m = Quantity(t, side + "_x_m", 0.0, kOffset);
  e.h_m = Quantity(t, side + "_h_m", 0.0, kOffset);
  return e;
}

// The [vehicle] table: name, texts, plane and the track quantity the inputs follow.
void ReadHead(const TomlTable& root, Vehicle& v) {
  const toml::table* table = root.table().get_as<toml::table>("vehicle");
  if (table == nullptr) throw root.Error("vehicle", "missing [vehicle] table (name, plane)");
  const TomlTable head(*table, root.file(), "vehicle.",
                       {"name", "description", "source", "plane", "input_quantity"});
  v.name = Text(head, "name");
  v.description = Text(head, "description", "");
  v.source = Text(head, "source", "");
  const std::string plane = Text(head, "plane");
  const std::optional<Plane> p = kPlaneNames.Parse(plane);
  if (!p)
    throw head.Error("plane", "got \"" + plane + "\"; expected " + kPlaneNames.Alternatives());
  v.plane = *p;
  v.input_quantity = Text(head, "input_quantity",
                          v.plane == Plane::kVertical ? "vertical_profile" : "lateral_alignment");
  if (v.input_quantity != "vertical_profile" && v.input_quantity != "lateral_alignment" &&
      v.input_quantity != "cross_level") {
    throw head.Error("input_quantity",
                     "expected vertical_profile | lateral_alignment | cross_level");
  }
}

// Bodies, inputs, elements and wheelsets share one namespace, with "ground" reserved.
class PartNames {
 public:
  // Reads the name of the part `t` and claims it; returns `t` named by it ("body B1.").
  TomlTable Claim(const TomlTable& t, const std::string& kind) {
    const std::string name = Text(t, "name");
    if (name.empty()) throw t.Error("name", "expected a non-empty name");
    if (!names_.insert(name).second) {
      throw t.Error("name", "\"" + name +
                                "\" is already used (body, input and element names must be unique; "
                                "\"ground\" is reserved)");
    }
    return t.WithPrefix(kind + " " + name + ".");
  }

 private:
  std::set<std::string> names_{"ground"};
};

Body ReadBody(const TomlTable& part, Plane plane, PartNames& names) {
  const TomlTable t = names.Claim(part, "body");
  Body b;
  b.name = Text(t, "name");
  b.centre_input = Text(t, "centre_on_input", "");
  if (b.centre_input.empty()) {
    b.mass_kg = Quantity(t, "mass_kg", std::nullopt, kMass);
  } else if (t.Has("mass_kg")) {
    // Its translation is prescribed by the track: the mass would enter nothing.
    throw t.Error(
        "mass_kg",
        "a body whose centre follows an input (centre_on_input) has no bounce or sway degree "
        "of freedom, so its mass enters nothing; expected no mass_kg");
  }
  b.pitch_inertia_kgm2 = Quantity(t, "pitch_inertia_kgm2", 0.0, kInertia);
  b.yaw_inertia_kgm2 = Quantity(t, "yaw_inertia_kgm2", 0.0, kInertia);
  b.roll_inertia_kgm2 = Quantity(t, "roll_inertia_kgm2", 0.0, kInertia);
  if (!b.centre_input.empty() &&
      b.pitch_inertia_kgm2 + b.yaw_inertia_kgm2 + b.roll_inertia_kgm2 == 0) {
    throw t.Error(
        "centre_on_input",
        "a body whose centre follows an input keeps only its rotations; expected a pitch, "
        "yaw or roll inertia > 0");
  }
  if (plane == Plane::kVertical && (b.yaw_inertia_kgm2 > 0 || b.roll_inertia_kgm2 > 0)) {
    throw t.TableError("yaw and roll inertias belong to a lateral vehicle (plane = \"lateral\")");
  }
  if (plane == Plane::kLateral && b.pitch_inertia_kgm2 > 0) {
    throw t.TableError("a pitch inertia belongs to a vertical vehicle (plane = \"vertical\")");
  }
  b.line = Line(t);
  return b;
}

WheelInput ReadInput(const TomlTable& part, PartNames& names) {
  const TomlTable t = names.Claim(part, "input");
  WheelInput in;
  in.name = Text(t, "name");
  in.distance_m = Quantity(t, "distance_m", std::nullopt, kDistance);
  in.track_stiffness_n_per_m = Quantity(t, "track_stiffness_n_per_m", 0.0, kStiffness);
  in.line = Line(t);
  return in;
}

// The key `direction` of t: a name of `names` that `in_plane` accepts, `fallback` if absent. The
// message lists only the directions of the vehicle's plane, in the table's order.
template <typename E, std::size_t N, typename InPlane>
E ReadPlaneDirection(const TomlTable& t, const EnumNames<E, N>& names, E fallback,
                     InPlane in_plane) {
  const std::string dir = Text(t, "direction", std::string(names.Name(fallback)));
  const std::optional<E> d = names.Parse(dir);
  if (d && in_plane(*d)) return *d;
  std::string expected;
  for (const EnumName<E>& e : names) {
    if (!in_plane(e.value)) continue;
    expected += (expected.empty() ? "expected " : " | ") + std::string(e.name);
  }
  throw t.Error("direction", expected);
}

// An element acts along the plane's axis, or about the rotations the plane has: pitch in the
// vertical plane, yaw and roll in the lateral.
Direction ReadElementDirection(const TomlTable& t, Plane plane) {
  return ReadPlaneDirection(t, kDirectionNames, Direction::kTranslational, [plane](Direction d) {
    if (d == Direction::kTranslational) return true;
    return (d == Direction::kPitch) == (plane == Plane::kVertical);
  });
}

Element ReadElement(const TomlTable& part, Plane plane, PartNames& names) {
  const TomlTable t = names.Claim(part, "element");
  Element e;
  e.name = Text(t, "name");
  e.from = ReadEndpoint(t, "from");
  e.to = ReadEndpoint(t, "to");
  e.direction = ReadElementDirection(t, plane);
  e.stiffness = Quantity(t, "stiffness", 0.0, kStiffness);
  e.damping = Quantity(t, "damping", 0.0, kDamping);
  e.inertance = Quantity(t, "inertance", 0.0, kInertance);
  if (e.stiffness == 0 && e.damping == 0 && e.inertance == 0) {
    throw t.TableError(
        "expected stiffness > 0, damping > 0 or inertance > 0 (an element that does nothing)");
  }
  e.line = Line(t);
  return e;
}

// Creep: explicit f11/f22, or the thesis's rule f = factor * 2000 W^(2/3) N (eq 5.19, 7.5).
void ReadCreep(const TomlTable& t, Wheelset& ws) {
  const bool rule = t.Has("creep_rule_factor");
  if (rule && (t.Has("f11_n") || t.Has("f22_n"))) {
    throw t.TableError("give either creep_rule_factor or f11_n/f22_n, not both");
  }
  if (rule) {
    const double factor = Quantity(t, "creep_rule_factor", std::nullopt, kCreepFactor);
    ws.f22_n = factor * 2000.0 * std::pow(ws.axle_load_n, 2.0 / 3.0);
    ws.f11_n = ws.f22_n;
  } else {
    ws.f11_n = Quantity(t, "f11_n", std::nullopt, kCreepCoefficient);
    ws.f22_n = Quantity(t, "f22_n", std::nullopt, kCreepCoefficient);
    if (!(ws.f22_n > 0)) throw t.Error("f22_n", "expected a lateral creep coefficient > 0 N");
  }
  if (const toml::node* ind = t.Get("independent_wheels")) {
    if (!ind->is_boolean()) throw t.Error("independent_wheels", "expected true | false");
    if (ind->as_boolean()->get()) ws.f11_n = 0;  // no steering couple (§2.3.4, eq 5.2)
  }
}

// Wheel-rail geometry and the tread and flange contact stiffnesses.
void ReadContact(const TomlTable& t, Wheelset& ws) {
  ws.conicity = Quantity(t, "conicity", 0.0, kConicity);
  ws.rolling_radius_m = Quantity(t, "rolling_radius_m", std::nullopt, kRadius);
  ws.semi_gauge_m = Quantity(t, "semi_gauge_m", std::nullopt, kRadius);
  ws.kg_tread_n_per_m = Quantity(t, "kg_tread_n_per_m", std::nullopt, kStiffness);
  ws.kg_flange_n_per_m = Quantity(t, "kg_flange_n_per_m", 0.0, kStiffness);
  ws.flange_clearance_m = Quantity(t, "flange_clearance_m", 0.0, kClearance);
  if ((ws.kg_flange_n_per_m > 0) != (ws.flange_clearance_m > 0)) {
    throw t.TableError(
        "flange contact needs both kg_flange_n_per_m > 0 and flange_clearance_m > 0");
  }
  if (ws.kg_flange_n_per_m > 0 && ws.kg_flange_n_per_m < ws.kg_tread_n_per_m) {
    throw t.Error("kg_flange_n_per_m",
                  "expected >= kg_tread_n_per_m (the flange is the stiffer contact)");
  }
}

Wheelset ReadWheelset(const TomlTable& part, PartNames& names) {
  const TomlTable t = names.Claim(part, "wheelset");
  Wheelset ws;
  ws.name = Text(t, "name");
  ws.body = Text(t, "body");
  ws.x_m = Quantity(t, "x_m", 0.0, kOffset);
  ws.input = Text(t, "input");
  ws.axle_load_n = Quantity(t, "axle_load_n", std::nullopt, kLoad);
  ReadCreep(t, ws);
  ReadContact(t, ws);
  ws.line = Line(t);
  return ws;
}

// An output is read along the plane's axis (the default) or about its rotations: vertical or
// pitch in the vertical plane, lateral, yaw or roll in the lateral.
OutputDirection ReadOutputDirection(const TomlTable& t, Plane plane) {
  const bool vertical = plane == Plane::kVertical;
  return ReadPlaneDirection(
      t, kOutputDirectionNames, vertical ? OutputDirection::kVertical : OutputDirection::kLateral,
      [vertical](OutputDirection d) {
        return (d == OutputDirection::kVertical || d == OutputDirection::kPitch) == vertical;
      });
}

OutputPoint ReadOutput(const TomlTable& part, Plane plane, std::set<std::string>& out_names) {
  OutputPoint o;
  o.name = Text(part, "name");
  if (!out_names.insert(o.name).second) throw part.Error("name", "duplicate output");
  const TomlTable t = part.WithPrefix("output " + o.name + ".");
  o.body = Text(t, "body", "");
  o.input = Text(t, "input", "");
  if (o.body.empty() == o.input.empty()) {
    throw t.TableError("expected exactly one of body = \"...\" or input = \"...\"");
  }
  o.x_m = Quantity(t, "x_m", 0.0, kOffset);
  o.h_m = Quantity(t, "h_m", 0.0, kOffset);
  o.direction = ReadOutputDirection(t, plane);
  o.force_mass_kg = Quantity(t, "force_mass_kg", 0.0, kForceMass);
  o.wheel_load_n = Quantity(t, "wheel_load_n", 0.0, kWheelLoad);
  o.line = Line(t);
  return o;
}

ThesisResonance ReadThesisResonance(const TomlTable& t) {
  ThesisResonance tr;
  tr.table = Text(t, "table");
  tr.label = Text(t, "label");
  tr.dof = Text(t, "dof");
  if (t.Has("freq_hz")) tr.freq_hz = Quantity(t, "freq_hz", std::nullopt, kFrequency);
  tr.note = Text(t, "note", "");
  return tr;
}

// The keys each kind of part may have.
// clang-format off
constexpr const char* kBodyKeys[] = {"name", "mass_kg", "pitch_inertia_kgm2", "yaw_inertia_kgm2",
                                     "roll_inertia_kgm2", "centre_on_input", "source"};
constexpr const char* kInputKeys[] = {"name", "distance_m", "track_stiffness_n_per_m", "source"};
constexpr const char* kElementKeys[] = {"name", "from", "from_x_m", "from_h_m", "to", "to_x_m",
                                        "to_h_m", "direction", "stiffness", "damping", "inertance",
                                        "source"};
constexpr const char* kWheelsetKeys[] = {"name", "body", "x_m", "input", "axle_load_n", "f11_n",
                                         "f22_n", "creep_rule_factor", "independent_wheels",
                                         "conicity", "rolling_radius_m", "semi_gauge_m",
                                         "kg_tread_n_per_m", "kg_flange_n_per_m",
                                         "flange_clearance_m", "source"};
constexpr const char* kOutputKeys[] = {"name", "body", "input", "x_m", "h_m", "direction",
                                       "force_mass_kg", "wheel_load_n", "source"};
constexpr const char* kThesisResonanceKeys[] = {"table", "label", "dof", "freq_hz", "note"};
// clang-format on

// Reads each table of the root's array `key` (none when it is absent and not `required`), its
// keys checked against `allowed` and named "key.", with `read`, and appends it to `out`.
template <typename T, typename ReadOne>
void ReadEach(const TomlTable& root, const std::string& key, bool required,
              std::span<const char* const> allowed, std::vector<T>& out, ReadOne read) {
  const toml::array* arr = Parts(root, key, required);
  if (arr == nullptr) return;
  for (const toml::node& node : *arr)
    out.push_back(read(TomlTable(*node.as_table(), root.file(), key + ".", allowed)));
}

Vehicle Parse(const toml::table& table, const std::string& file) {
  const TomlTable root(
      table, file, "",
      {"vehicle", "body", "input", "element", "wheelset", "output", "thesis_resonance"});
  Vehicle v;
  v.file = file;
  ReadHead(root, v);
  const Plane plane = v.plane;
  PartNames names;
  ReadEach(root, "body", true, kBodyKeys, v.bodies,
           [&](const TomlTable& t) { return ReadBody(t, plane, names); });
  ReadEach(root, "input", true, kInputKeys, v.inputs,
           [&](const TomlTable& t) { return ReadInput(t, names); });
  ReadEach(root, "element", false, kElementKeys, v.elements,
           [&](const TomlTable& t) { return ReadElement(t, plane, names); });
  if (Parts(root, "wheelset", false) != nullptr && plane != Plane::kLateral) {
    throw root.Error("wheelset", "wheelsets belong to a lateral vehicle (plane = \"lateral\")");
  }
  ReadEach(root, "wheelset", false, kWheelsetKeys, v.wheelsets,
           [&](const TomlTable& t) { return ReadWheelset(t, names); });
  std::set<std::string> out_names;
  ReadEach(root, "output", true, kOutputKeys, v.outputs,
           [&](const TomlTable& t) { return ReadOutput(t, plane, out_names); });
  ReadEach(root, "thesis_resonance", false, kThesisResonanceKeys, v.thesis_resonances,
           [&](const TomlTable& t) { return ReadThesisResonance(t); });
  return v;
}

}  // namespace

Vehicle ParseVehicleToml(const std::string& text, const std::string& display_path) {
  return Parse(ParseTomlText(text, display_path), display_path);
}

std::string ReadVehicleFileText(const std::string& path, const std::string& display_path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw InputError(InputLocation{.file = display_path},
                     "cannot read the vehicle file (expected a TOML file or a catalogue name; "
                     "see trackride vehicles)");
  }
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

Vehicle LoadVehicleFile(const std::string& path, const std::string& display_path) {
  return ParseVehicleToml(ReadVehicleFileText(path, display_path), display_path);
}

}  // namespace trackride::vehicle_response
