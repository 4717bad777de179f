// A class of manriding vehicle: the catalogue models that describe it, the points where its
// occupants ride and its wheels meet the rail, and the geometry of its kinematic limits.
// Files: data/classes/*.toml (docs/speeds.md, "Vehicle classes"); a user's own class file
// works wherever a class name does.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/artefact.h"
#include "core/enum_names.h"
#include "speeds/criteria.h"

namespace trackride::speeds {

// Which of a class's models a check reads: the vertical-plane model (driven by the vertical
// profile) or the lateral one (driven by lateral alignment).
enum class ModelPlane { kVertical, kLateral };
inline constexpr auto kModelPlaneNames = MakeEnumNames<ModelPlane>(
    {{ModelPlane::kVertical, "vertical"}, {ModelPlane::kLateral, "lateral"}});

enum class Role { kPassenger, kDriver };
inline constexpr auto kRoleNames =
    MakeEnumNames<Role>({{Role::kPassenger, "passenger"}, {Role::kDriver, "driver"}});

// Where a person rides, judged against the ride boundary (thesis §4.2.3).
struct Occupant {
  std::string name;  // "passengers at the front of the car-body"
  ModelPlane model = ModelPlane::kVertical;
  std::string output;  // an output point of that model (a translational one)
  Role role = Role::kPassenger;
  RideAxis axis = RideAxis::kZ;  // z in the vertical model, xy in the lateral one, unless stated
  Exposure exposure;             // default: passengers 1 h, drivers 4 h (§4.2.3)
  int line = 0;
};

enum class WheelCriterion { kWheelClimb, kWheelLift };
inline constexpr auto kWheelCriterionNames = MakeEnumNames<WheelCriterion>(
    {{WheelCriterion::kWheelClimb, "wheel_climb"}, {WheelCriterion::kWheelLift, "wheel_lift"}});

// A wheel judged for derailment: Q/P = sqrt(2) m a_rms / P with the lateral acceleration of the
// output (eq 4.24-4.25), or Delta P / P = sqrt(2) m_e a_rms / P with its vertical one (eq 4.29).
struct WheelCheck {
  std::string name;  // "leading pair of wheels"
  ModelPlane model = ModelPlane::kLateral;
  std::string output;
  WheelCriterion criterion = WheelCriterion::kWheelClimb;
  double force_mass_kg = 0;  // m (pair of wheels) or m_e (effective mass)
  double wheel_load_n = 0;   // P, the nominal wheel load (half the axle load, §4.3.5)
  int line = 0;
};

// The geometry of the kinematic limits (eq 4.30-4.34); a limit whose geometry is not given is
// not checked, and the class says so.
struct ClassGeometry {
  std::optional<double> wheelbase_m;           // 2b, of the stiffest frame (car, bogie or cab)
  std::optional<double> flange_depth_m;        // h
  std::optional<double> overhang_m;            // c, beyond the outer axle
  std::optional<double> overhang_clearance_m;  // z_c, under the overhang's end
};

struct VehicleClass {
  std::string name;
  std::string description;
  std::string source;       // thesis sections
  std::string file;         // as shown in messages and provenance ("classes/NAME.toml" or as given)
  std::string path;         // the file read
  bool shipped = false;     // one of trackride's own classes (not a user's file)
  bool manriding = true;    // run by default when a survey names no classes
  std::string vertical_model;  // catalogue name or vehicle file; empty if none
  std::string lateral_model;
  std::vector<Occupant> occupants;
  std::vector<WheelCheck> wheels;
  ClassGeometry geometry;
  std::vector<std::string> notes;  // what the class does not check, and why

  Json ToJson() const;
};

// Reads a class file. Throws InputError naming file, line and key for a malformed file.
// `ride` gives the exposures a class may name.
VehicleClass LoadClassFile(const std::filesystem::path& path, const std::string& display,
                           const RideCriteria& ride);

// Names of the classes in `dir` (file stems), sorted.
std::vector<std::string> ClassNames(const std::filesystem::path& dir);
// A path to an existing file is read as a class file; otherwise `name_or_path` must name a class
// in `dir`. Throws InputError (field `field`, "classes" where a command's option gave the name)
// listing the classes, with the closest name.
VehicleClass LoadClass(const std::string& name_or_path, const std::filesystem::path& dir,
                       const RideCriteria& ride, const std::string& field = "classes");

}  // namespace trackride::speeds
