#include "speeds/vehicle_class.h"

#include <algorithm>

#include "core/toml_reader.h"

namespace trackride::speeds {
namespace {

namespace fs = std::filesystem;

// The value the string at `key` names; throws "expected a | b, got \"...\"" for another.
template <typename E, std::size_t N>
E ReadChoice(const TomlTable& t, const std::string& key, const EnumNames<E, N>& names) {
  const std::string word = t.String(key);
  if (const auto value = names.Parse(word)) return *value;
  throw t.Error(key, "expected " + names.Alternatives() + ", got \"" + word + "\"");
}

ModelPlane ReadPlane(const TomlTable& t, const VehicleClass& c) {
  const ModelPlane p = ReadChoice(t, "model", kModelPlaneNames);
  if ((p == ModelPlane::kVertical ? c.vertical_model : c.lateral_model).empty()) {
    const std::string m(kModelPlaneNames.Name(p));
    throw t.Error("model", "the class names no " + m + " model ([class] " + m + " = \"...\")");
  }
  return p;
}

int Line(const toml::table& t) { return static_cast<int>(t.source().begin.line); }

}  // namespace

VehicleClass LoadClassFile(const fs::path& path, const std::string& display, const RideCriteria& ride) {
  const toml::table doc = ParseTomlFile(path, display);
  const TomlTable top(doc, display, "", {"class", "geometry", "occupant", "wheel"});
  VehicleClass c;
  c.file = display;
  c.path = path.string();
  {
    const TomlTable t = top.Table("class", {"name", "description", "source", "manriding", "vertical", "lateral", "notes"});
    c.name = t.Name("name");
    c.description = t.String("description");
    c.source = t.String("source");
    c.manriding = t.Bool("manriding");
    c.vertical_model = t.OptionalString("vertical").value_or("");
    c.lateral_model = t.OptionalString("lateral").value_or("");
    if (c.vertical_model.empty() && c.lateral_model.empty()) {
      throw t.Error("vertical", "expected a vertical or a lateral model (a catalogue name or a vehicle file)");
    }
    if (t.Has("notes")) c.notes = t.StringList("notes");
  }
  if (top.Has("geometry")) {
    const TomlTable g = top.Table("geometry", {"wheelbase_m", "flange_depth_m", "overhang_m", "overhang_clearance_m"});
    c.geometry.wheelbase_m = g.OptionalNumber("wheelbase_m", 0.3, 30, "wheelbase 2b in m");
    c.geometry.flange_depth_m = g.OptionalNumber("flange_depth_m", 0.005, 0.1, "flange depth h in m");
    c.geometry.overhang_m = g.OptionalNumber("overhang_m", 0.1, 20, "overhang c in m");
    c.geometry.overhang_clearance_m = g.OptionalNumber("overhang_clearance_m", 0.01, 2, "clearance z_c in m");
    if (c.geometry.wheelbase_m.has_value() != c.geometry.flange_depth_m.has_value()) {
      throw g.Error(c.geometry.wheelbase_m ? "flange_depth_m" : "wheelbase_m",
                    "the twist limit needs both wheelbase_m and flange_depth_m");
    }
    if (c.geometry.overhang_m.has_value() != c.geometry.overhang_clearance_m.has_value()) {
      throw g.Error(c.geometry.overhang_m ? "overhang_clearance_m" : "overhang_m",
                    "the change-of-gradient limit needs both overhang_m and overhang_clearance_m");
    }
  }
  int k = 0;
  for (const toml::table* o : top.Tables("occupant", false)) {
    const TomlTable t(*o, display, "occupant[" + std::to_string(k++) + "].",
                      {"name", "model", "output", "role", "axis", "exposure"});
    Occupant p;
    p.name = t.Name("name");
    p.model = ReadPlane(t, c);
    p.output = t.Name("output");
    p.role = ReadChoice(t, "role", kRoleNames);
    p.axis = p.model == ModelPlane::kVertical ? RideAxis::kZ : RideAxis::kXY;
    if (t.Has("axis")) p.axis = ReadChoice(t, "axis", kRideAxisNames);
    // Thesis §4.2.3: a face worker's daily exposure is taken as 1 h, a driver's as 4 h.
    const std::string exposure = t.OptionalString("exposure").value_or(p.role == Role::kPassenger ? "1 h" : "4 h");
    try {
      p.exposure = ParseExposure(exposure, t.prefix() + "exposure");
      ride.ExposureIndex(p.exposure, t.prefix() + "exposure");
    } catch (const InputError& e) {
      throw t.Error("exposure", e.problem());
    }
    p.line = Line(*o);
    c.occupants.push_back(std::move(p));
  }
  k = 0;
  for (const toml::table* w : top.Tables("wheel", false)) {
    const TomlTable t(*w, display, "wheel[" + std::to_string(k++) + "].",
                      {"name", "model", "output", "criterion", "force_mass_kg", "wheel_load_n"});
    WheelCheck x;
    x.name = t.Name("name");
    x.model = ReadPlane(t, c);
    x.output = t.Name("output");
    x.criterion = ReadChoice(t, "criterion", kWheelCriterionNames);
    if ((x.criterion == WheelCriterion::kWheelClimb) != (x.model == ModelPlane::kLateral)) {
      throw t.Error("criterion", x.criterion == WheelCriterion::kWheelClimb
                                     ? "wheel climb is judged on a lateral acceleration: expected model = \"lateral\""
                                     : "wheel lift is judged on a vertical acceleration: expected model = \"vertical\"");
    }
    x.force_mass_kg = t.Number("force_mass_kg", 1, 1e5, "mass in kg");
    x.wheel_load_n = t.Number("wheel_load_n", 10, 1e6, "wheel load in N");
    x.line = Line(*w);
    c.wheels.push_back(std::move(x));
  }
  if (c.occupants.empty() && c.wheels.empty()) {
    throw InputError({.file = display, .field = "occupant"}, "expected at least one [[occupant]] or [[wheel]]");
  }
  return c;
}

std::vector<std::string> ClassNames(const fs::path& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (e.path().extension() == ".toml") names.push_back(e.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

VehicleClass LoadClass(const std::string& s, const fs::path& dir, const RideCriteria& ride, const std::string& field) {
  std::error_code ec;
  if (fs::is_regular_file(s, ec)) return LoadClassFile(s, s, ride);
  const auto names = ClassNames(dir);
  if (std::find(names.begin(), names.end(), s) != names.end()) {
    VehicleClass c = LoadClassFile(dir / (s + ".toml"), "classes/" + s + ".toml", ride);
    c.shipped = true;
    return c;
  }
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  std::string problem = "\"" + s + "\" is neither a class file nor a vehicle class";
  if (const auto close = ClosestWord(s, names)) problem += "; did you mean \"" + *close + "\"?";
  throw InputError(InputLocation{.field = field}, problem + " (classes: " + list + ")");
}

Json VehicleClass::ToJson() const {
  Json occ = Json::array();
  for (const Occupant& o : occupants) {
    occ.push_back({{"name", o.name},
                   {"model", std::string(kModelPlaneNames.Name(o.model))},
                   {"output", o.output},
                   {"role", std::string(kRoleNames.Name(o.role))},
                   {"axis", std::string(kRideAxisNames.Name(o.axis))},
                   {"exposure", o.exposure.label}});
  }
  Json wh = Json::array();
  for (const WheelCheck& w : wheels) {
    wh.push_back({{"name", w.name},
                  {"model", std::string(kModelPlaneNames.Name(w.model))},
                  {"output", w.output},
                  {"criterion", std::string(kWheelCriterionNames.Name(w.criterion))},
                  {"force_mass_kg", w.force_mass_kg},
                  {"wheel_load_n", w.wheel_load_n}});
  }
  const auto opt = [](const std::optional<double>& v) { return v ? Json(*v) : Json(nullptr); };
  return Json{{"name", name},
              {"description", description},
              {"source", source},
              {"file", file},
              {"manriding", manriding},
              {"vertical_model", vertical_model.empty() ? Json(nullptr) : Json(vertical_model)},
              {"lateral_model", lateral_model.empty() ? Json(nullptr) : Json(lateral_model)},
              {"occupants", occ},
              {"wheels", wh},
              {"geometry",
               {{"wheelbase_m", opt(geometry.wheelbase_m)}, {"flange_depth_m", opt(geometry.flange_depth_m)},
                {"overhang_m", opt(geometry.overhang_m)}, {"overhang_clearance_m", opt(geometry.overhang_clearance_m)}}},
              {"notes", notes}};
}

}  // namespace trackride::speeds
