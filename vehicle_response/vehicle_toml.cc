// Reading a vehicle file (format in docs/vehicles.md).
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include <toml++/toml.h>

#include "core/artefact.h"
#include "core/error.h"
#include "core/toml_reader.h"
#include "vehicle_response/vehicle.h"

namespace trackride::vehicle_response {
namespace {

// The physical range of a parameter: wide enough for any rail vehicle and
// for the idealisations the catalogue uses (a rigid spring of 1e15 N/m), narrow enough that a
// slip of units or of exponent (a mass of 1e300 kg) is refused before it reaches the solver.
struct Range {
  double lo, hi;
  bool lo_open;
  const char* what;  // with its unit

  bool Contains(double v) const { return std::isfinite(v) && (lo_open ? v > lo : v >= lo) && v <= hi; }
  std::string Text() const {
    return std::string(what) + " in " + (lo_open ? "(" : "[") + FormatDouble(lo) + ", " + FormatDouble(hi) + "]";
  }
};
constexpr Range kMass{1e-2, 1e6, false, "a mass in kg"};
constexpr Range kInertia{0, 1e8, false, "an inertia in kg m2"};
constexpr Range kDistance{0, 200, false, "a distance along the vehicle in m"};
constexpr Range kOffset{-100, 100, false, "a position on the body in m"};
constexpr Range kStiffness{0, 1e16, false, "a stiffness in N/m (N m/rad for a rotation)"};
constexpr Range kDamping{0, 1e12, false, "a damping coefficient in N s/m (N m s/rad)"};
constexpr Range kInertance{0, 1e8, false, "an inertance in kg (kg m2)"};
constexpr Range kLoad{0, 1e7, true, "a load in N"};
constexpr Range kWheelLoad{0, 1e7, false, "a load in N"};
constexpr Range kCreepCoefficient{0, 1e10, false, "a creep coefficient in N"};
constexpr Range kCreepFactor{0, 10, true, "a factor on the creep rule"};
constexpr Range kConicity{0, 1, false, "an effective conicity"};
constexpr Range kRadius{0, 2, true, "a wheel radius or semi-gauge in m"};
constexpr Range kClearance{0, 0.1, false, "a flange clearance in m"};
constexpr Range kFrequency{0, 1000, true, "a frequency in Hz"};
constexpr Range kForceMass{0, 1e6, false, "a mass in kg"};
// A model beyond these is no rail vehicle, and its eigen-solution would take minutes.
constexpr std::size_t kMaxBodies = 50;
constexpr std::size_t kMaxParts = 500;  // inputs, elements, wheelsets, outputs each

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void Fail(const toml::node* node, const std::string& field,
                         const std::string& problem) const {
    InputLocation where{.file = file_, .field = field};
    if (node != nullptr) {
      where.line = node->source().begin.line;
      where.column = static_cast<int>(node->source().begin.column);
    }
    throw InputError(where, problem);
  }
  [[noreturn]] void FailLine(int line, const std::string& field, const std::string& problem) const {
    throw InputError(InputLocation{.file = file_, .line = line, .field = field}, problem);
  }

  // Rejects keys outside `allowed` (typos must not be silently ignored).
  void CheckKeys(const toml::table& t, const std::string& where,
                 const std::set<std::string>& allowed) const {
    for (const auto& [key, node] : t) {
      const std::string k(key.str());
      if (!allowed.count(k)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        const std::string hint = DidYouMean(k, {allowed.begin(), allowed.end()});
        Fail(&node, (where.empty() ? "" : where + ".") + k,
             "unknown key" + (hint.empty() ? "; expected one of " + list : hint));
      }
    }
  }

  std::string String(const toml::table& t, const std::string& where, const std::string& key,
                     std::optional<std::string> fallback = std::nullopt) const {
    const toml::node* n = t.get(key);
    if (n == nullptr) {
      if (fallback) return *fallback;
      Fail(&t, where + "." + key, "missing; expected a string");
    }
    if (!n->is_string()) Fail(n, where + "." + key, "expected a string");
    std::string v = n->as_string()->get();
    if (HasControl(v)) Fail(n, where + "." + key, "expected a string without control characters, got \"" + v + "\"");
    return v;
  }

  // A finite number (integer or float) within `range`.
  double Number(const toml::table& t, const std::string& where, const std::string& key,
                std::optional<double> fallback, const Range& range) const {
    const toml::node* n = t.get(key);
    const std::string expected = "expected " + range.Text();
    if (n == nullptr) {
      if (fallback) return *fallback;
      Fail(&t, where + "." + key, "missing; " + expected);
    }
    double v = 0;
    if (n->is_integer()) {
      v = static_cast<double>(n->as_integer()->get());
    } else if (n->is_floating_point()) {
      v = n->as_floating_point()->get();
    } else {
      Fail(n, where + "." + key, expected);
    }
    if (!range.Contains(v)) Fail(n, where + "." + key, "got " + FormatDouble(v) + "; " + expected);
    return v;
  }

  const toml::array* Array(const toml::table& root, const std::string& key, bool required) const {
    const toml::node* n = root.get(key);
    if (n == nullptr) {
      if (required) Fail(&root, key, "missing; expected at least one [[" + key + "]] table");
      return nullptr;
    }
    if (!n->is_array_of_tables()) Fail(n, key, "expected an array of tables [[" + key + "]]");
    const std::size_t cap = key == "body" ? kMaxBodies : kMaxParts;
    if (n->as_array()->size() > cap) {
      Fail(n, key, "expected at most " + std::to_string(cap) + " [[" + key + "]] tables, found " +
                       std::to_string(n->as_array()->size()));
    }
    return n->as_array();
  }

  int Line(const toml::node& n) const { return static_cast<int>(n.source().begin.line); }
  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

Endpoint ReadEndpoint(const Reader& r, const toml::table& t, const std::string& where,
                      const std::string& side) {
  Endpoint e;
  e.target = r.String(t, where, side);
  e.x_m = r.Number(t, where, side + "_x_m", 0.0, kOffset);
  e.h_m = r.Number(t, where, side + "_h_m", 0.0, kOffset);
  return e;
}

// The [vehicle] table: name, texts, plane and the track quantity the inputs follow.
void ReadHead(const Reader& r, const toml::table& root, Vehicle& v) {
  const toml::table* head = root.get_as<toml::table>("vehicle");
  if (head == nullptr) r.Fail(&root, "vehicle", "missing [vehicle] table (name, plane)");
  r.CheckKeys(*head, "vehicle", {"name", "description", "source", "plane", "input_quantity"});
  v.name = r.String(*head, "vehicle", "name");
  v.description = r.String(*head, "vehicle", "description", "");
  v.source = r.String(*head, "vehicle", "source", "");
  const std::string plane = r.String(*head, "vehicle", "plane");
  const std::optional<Plane> p = kPlaneNames.Parse(plane);
  if (!p) {
    r.Fail(head->get("plane"), "vehicle.plane",
           "got \"" + plane + "\"; expected " + kPlaneNames.Alternatives());
  }
  v.plane = *p;
  v.input_quantity = r.String(*head, "vehicle", "input_quantity",
                              v.plane == Plane::kVertical ? "vertical_profile" : "lateral_alignment");
  if (v.input_quantity != "vertical_profile" && v.input_quantity != "lateral_alignment" &&
      v.input_quantity != "cross_level") {
    r.Fail(head->get("input_quantity"), "vehicle.input_quantity",
           "expected vertical_profile | lateral_alignment | cross_level");
  }
}

// Bodies, inputs, elements and wheelsets share one namespace, with "ground" reserved.
class PartNames {
 public:
  explicit PartNames(const Reader& r) : r_(r) {}

  void Claim(const toml::table& t, const std::string& where, const std::string& name) {
    if (name.empty()) r_.Fail(&t, where + ".name", "expected a non-empty name");
    if (!names_.insert(name).second) {
      r_.Fail(t.get("name"), where + ".name",
              "\"" + name +
                  "\" is already used (body, input and element names must be unique; "
                  "\"ground\" is reserved)");
    }
  }

 private:
  const Reader& r_;
  std::set<std::string> names_{"ground"};
};

Body ReadBody(const Reader& r, const toml::table& t, Plane plane, PartNames& names) {
  const std::string w = "body";
  r.CheckKeys(t, w,
              {"name", "mass_kg", "pitch_inertia_kgm2", "yaw_inertia_kgm2", "roll_inertia_kgm2",
               "centre_on_input", "source"});
  Body b;
  b.name = r.String(t, w, "name");
  names.Claim(t, w, b.name);
  const std::string wb = "body " + b.name;
  b.centre_input = r.String(t, wb, "centre_on_input", "");
  if (b.centre_input.empty()) {
    b.mass_kg = r.Number(t, wb, "mass_kg", std::nullopt, kMass);
  } else if (t.get("mass_kg") != nullptr) {
    // Its translation is prescribed by the track: the mass would enter nothing.
    r.Fail(t.get("mass_kg"), wb + ".mass_kg",
           "a body whose centre follows an input (centre_on_input) has no bounce or sway degree "
           "of freedom, so its mass enters nothing; expected no mass_kg");
  }
  b.pitch_inertia_kgm2 = r.Number(t, wb, "pitch_inertia_kgm2", 0.0, kInertia);
  b.yaw_inertia_kgm2 = r.Number(t, wb, "yaw_inertia_kgm2", 0.0, kInertia);
  b.roll_inertia_kgm2 = r.Number(t, wb, "roll_inertia_kgm2", 0.0, kInertia);
  if (!b.centre_input.empty() &&
      b.pitch_inertia_kgm2 + b.yaw_inertia_kgm2 + b.roll_inertia_kgm2 == 0) {
    r.Fail(&t, wb + ".centre_on_input",
           "a body whose centre follows an input keeps only its rotations; expected a pitch, "
           "yaw or roll inertia > 0");
  }
  if (plane == Plane::kVertical && (b.yaw_inertia_kgm2 > 0 || b.roll_inertia_kgm2 > 0)) {
    r.Fail(&t, wb, "yaw and roll inertias belong to a lateral vehicle (plane = \"lateral\")");
  }
  if (plane == Plane::kLateral && b.pitch_inertia_kgm2 > 0) {
    r.Fail(&t, wb, "a pitch inertia belongs to a vertical vehicle (plane = \"vertical\")");
  }
  b.line = r.Line(t);
  return b;
}

WheelInput ReadInput(const Reader& r, const toml::table& t, PartNames& names) {
  r.CheckKeys(t, "input", {"name", "distance_m", "track_stiffness_n_per_m", "source"});
  WheelInput in;
  in.name = r.String(t, "input", "name");
  names.Claim(t, "input", in.name);
  in.distance_m = r.Number(t, "input " + in.name, "distance_m", std::nullopt, kDistance);
  in.track_stiffness_n_per_m =
      r.Number(t, "input " + in.name, "track_stiffness_n_per_m", 0.0, kStiffness);
  in.line = r.Line(t);
  return in;
}

// The key `direction` of t: a name of `names` that `in_plane` accepts, `fallback` if absent. The
// message lists only the directions of the vehicle's plane, in the table's order.
template <typename E, std::size_t N, typename InPlane>
E ReadPlaneDirection(const Reader& r, const toml::table& t, const std::string& w,
                     const EnumNames<E, N>& names, E fallback, InPlane in_plane) {
  const std::string dir = r.String(t, w, "direction", std::string(names.Name(fallback)));
  const std::optional<E> d = names.Parse(dir);
  if (d && in_plane(*d)) return *d;
  std::string expected;
  for (const EnumName<E>& e : names) {
    if (!in_plane(e.value)) continue;
    expected += (expected.empty() ? "expected " : " | ") + std::string(e.name);
  }
  r.Fail(t.get("direction"), w + ".direction", expected);
}

// An element acts along the plane's axis, or about the rotations the plane has: pitch in the
// vertical plane, yaw and roll in the lateral.
Direction ReadElementDirection(const Reader& r, const toml::table& t, const std::string& w,
                               Plane plane) {
  return ReadPlaneDirection(r, t, w, kDirectionNames, Direction::kTranslational,
                            [plane](Direction d) {
                              if (d == Direction::kTranslational) return true;
                              return (d == Direction::kPitch) == (plane == Plane::kVertical);
                            });
}

Element ReadElement(const Reader& r, const toml::table& t, Plane plane, PartNames& names) {
  r.CheckKeys(t, "element",
              {"name", "from", "from_x_m", "from_h_m", "to", "to_x_m", "to_h_m", "direction",
               "stiffness", "damping", "inertance", "source"});
  Element e;
  e.name = r.String(t, "element", "name");
  names.Claim(t, "element", e.name);
  const std::string w = "element " + e.name;
  e.from = ReadEndpoint(r, t, w, "from");
  e.to = ReadEndpoint(r, t, w, "to");
  e.direction = ReadElementDirection(r, t, w, plane);
  e.stiffness = r.Number(t, w, "stiffness", 0.0, kStiffness);
  e.damping = r.Number(t, w, "damping", 0.0, kDamping);
  e.inertance = r.Number(t, w, "inertance", 0.0, kInertance);
  if (e.stiffness == 0 && e.damping == 0 && e.inertance == 0) {
    r.Fail(&t, w,
           "expected stiffness > 0, damping > 0 or inertance > 0 (an element that does nothing)");
  }
  e.line = r.Line(t);
  return e;
}

// Creep: explicit f11/f22, or the thesis's rule f = factor * 2000 W^(2/3) N (eq 5.19, 7.5).
void ReadCreep(const Reader& r, const toml::table& t, const std::string& w, Wheelset& ws) {
  const bool rule = t.get("creep_rule_factor") != nullptr;
  if (rule && (t.get("f11_n") || t.get("f22_n"))) {
    r.Fail(&t, w, "give either creep_rule_factor or f11_n/f22_n, not both");
  }
  if (rule) {
    const double factor = r.Number(t, w, "creep_rule_factor", std::nullopt, kCreepFactor);
    ws.f22_n = factor * 2000.0 * std::pow(ws.axle_load_n, 2.0 / 3.0);
    ws.f11_n = ws.f22_n;
  } else {
    ws.f11_n = r.Number(t, w, "f11_n", std::nullopt, kCreepCoefficient);
    ws.f22_n = r.Number(t, w, "f22_n", std::nullopt, kCreepCoefficient);
    if (!(ws.f22_n > 0))
      r.Fail(t.get("f22_n"), w + ".f22_n", "expected a lateral creep coefficient > 0 N");
  }
  if (const auto* ind = t.get("independent_wheels")) {
    if (!ind->is_boolean()) r.Fail(ind, w + ".independent_wheels", "expected true | false");
    if (ind->as_boolean()->get()) ws.f11_n = 0;  // no steering couple (§2.3.4, eq 5.2)
  }
}

// Wheel-rail geometry and the tread and flange contact stiffnesses.
void ReadContact(const Reader& r, const toml::table& t, const std::string& w, Wheelset& ws) {
  ws.conicity = r.Number(t, w, "conicity", 0.0, kConicity);
  ws.rolling_radius_m = r.Number(t, w, "rolling_radius_m", std::nullopt, kRadius);
  ws.semi_gauge_m = r.Number(t, w, "semi_gauge_m", std::nullopt, kRadius);
  ws.kg_tread_n_per_m = r.Number(t, w, "kg_tread_n_per_m", std::nullopt, kStiffness);
  ws.kg_flange_n_per_m = r.Number(t, w, "kg_flange_n_per_m", 0.0, kStiffness);
  ws.flange_clearance_m = r.Number(t, w, "flange_clearance_m", 0.0, kClearance);
  if ((ws.kg_flange_n_per_m > 0) != (ws.flange_clearance_m > 0)) {
    r.Fail(&t, w, "flange contact needs both kg_flange_n_per_m > 0 and flange_clearance_m > 0");
  }
  if (ws.kg_flange_n_per_m > 0 && ws.kg_flange_n_per_m < ws.kg_tread_n_per_m) {
    r.Fail(t.get("kg_flange_n_per_m"), w + ".kg_flange_n_per_m",
           "expected >= kg_tread_n_per_m (the flange is the stiffer contact)");
  }
}

Wheelset ReadWheelset(const Reader& r, const toml::table& t, PartNames& names) {
  r.CheckKeys(t, "wheelset",
              {"name", "body", "x_m", "input", "axle_load_n", "f11_n", "f22_n", "creep_rule_factor",
               "independent_wheels", "conicity", "rolling_radius_m", "semi_gauge_m",
               "kg_tread_n_per_m", "kg_flange_n_per_m", "flange_clearance_m", "source"});
  Wheelset ws;
  ws.name = r.String(t, "wheelset", "name");
  names.Claim(t, "wheelset", ws.name);
  const std::string w = "wheelset " + ws.name;
  ws.body = r.String(t, w, "body");
  ws.x_m = r.Number(t, w, "x_m", 0.0, kOffset);
  ws.input = r.String(t, w, "input");
  ws.axle_load_n = r.Number(t, w, "axle_load_n", std::nullopt, kLoad);
  ReadCreep(r, t, w, ws);
  ReadContact(r, t, w, ws);
  ws.line = r.Line(t);
  return ws;
}

// An output is read along the plane's axis (the default) or about its rotations: vertical or
// pitch in the vertical plane, lateral, yaw or roll in the lateral.
OutputDirection ReadOutputDirection(const Reader& r, const toml::table& t, const std::string& w,
                                    Plane plane) {
  const bool vertical = plane == Plane::kVertical;
  return ReadPlaneDirection(
      r, t, w, kOutputDirectionNames,
      vertical ? OutputDirection::kVertical : OutputDirection::kLateral,
      [vertical](OutputDirection d) {
        return (d == OutputDirection::kVertical || d == OutputDirection::kPitch) == vertical;
      });
}

OutputPoint ReadOutput(const Reader& r, const toml::table& t, Plane plane,
                       std::set<std::string>& out_names) {
  r.CheckKeys(t, "output",
              {"name", "body", "input", "x_m", "h_m", "direction", "force_mass_kg", "wheel_load_n",
               "source"});
  OutputPoint o;
  o.name = r.String(t, "output", "name");
  if (!out_names.insert(o.name).second) r.Fail(t.get("name"), "output.name", "duplicate output");
  const std::string w = "output " + o.name;
  o.body = r.String(t, w, "body", "");
  o.input = r.String(t, w, "input", "");
  if (o.body.empty() == o.input.empty()) {
    r.Fail(&t, w, "expected exactly one of body = \"...\" or input = \"...\"");
  }
  o.x_m = r.Number(t, w, "x_m", 0.0, kOffset);
  o.h_m = r.Number(t, w, "h_m", 0.0, kOffset);
  o.direction = ReadOutputDirection(r, t, w, plane);
  o.force_mass_kg = r.Number(t, w, "force_mass_kg", 0.0, kForceMass);
  o.wheel_load_n = r.Number(t, w, "wheel_load_n", 0.0, kWheelLoad);
  o.line = r.Line(t);
  return o;
}

ThesisResonance ReadThesisResonance(const Reader& r, const toml::table& t) {
  r.CheckKeys(t, "thesis_resonance", {"table", "label", "dof", "freq_hz", "note"});
  ThesisResonance tr;
  tr.table = r.String(t, "thesis_resonance", "table");
  tr.label = r.String(t, "thesis_resonance", "label");
  tr.dof = r.String(t, "thesis_resonance", "dof");
  if (t.get("freq_hz"))
    tr.freq_hz = r.Number(t, "thesis_resonance", "freq_hz", std::nullopt, kFrequency);
  tr.note = r.String(t, "thesis_resonance", "note", "");
  return tr;
}

// Reads each table of `arr` (none when it is absent) with `read` and appends it to `out`.
template <typename T, typename ReadOne>
void ReadEach(const toml::array* arr, std::vector<T>& out, ReadOne read) {
  if (arr == nullptr) return;
  for (const auto& node : *arr) out.push_back(read(*node.as_table()));
}

Vehicle Parse(const toml::table& root, const std::string& file) {
  Reader r(file);
  r.CheckKeys(root, "",
              {"vehicle", "body", "input", "element", "wheelset", "output", "thesis_resonance"});
  Vehicle v;
  v.file = file;
  ReadHead(r, root, v);
  const Plane plane = v.plane;
  PartNames names(r);
  ReadEach(r.Array(root, "body", true), v.bodies,
           [&](const toml::table& t) { return ReadBody(r, t, plane, names); });
  ReadEach(r.Array(root, "input", true), v.inputs,
           [&](const toml::table& t) { return ReadInput(r, t, names); });
  ReadEach(r.Array(root, "element", false), v.elements,
           [&](const toml::table& t) { return ReadElement(r, t, plane, names); });
  const toml::array* wheelsets = r.Array(root, "wheelset", false);
  if (wheelsets != nullptr && plane != Plane::kLateral) {
    r.Fail(wheelsets, "wheelset", "wheelsets belong to a lateral vehicle (plane = \"lateral\")");
  }
  ReadEach(wheelsets, v.wheelsets, [&](const toml::table& t) { return ReadWheelset(r, t, names); });
  std::set<std::string> out_names;
  ReadEach(r.Array(root, "output", true), v.outputs,
           [&](const toml::table& t) { return ReadOutput(r, t, plane, out_names); });
  ReadEach(r.Array(root, "thesis_resonance", false), v.thesis_resonances,
           [&](const toml::table& t) { return ReadThesisResonance(r, t); });
  return v;
}

}  // namespace

Vehicle ParseVehicleToml(const std::string& text, const std::string& display_path) {
  toml::table root;
  try {
    root = toml::parse(text, display_path);
  } catch (const toml::parse_error& e) {
    throw InputError(InputLocation{.file = display_path,
                                   .line = static_cast<std::int64_t>(e.source().begin.line),
                                   .column = static_cast<int>(e.source().begin.column)},
                     "not valid TOML: " + std::string(e.description()));
  }
  return Parse(root, display_path);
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
