// The permissible speed of a vehicle class on a road (thesis §6.4.3, §8.5.2, §9.7; docs/speeds.md):
// the highest speed V such that every criterion of the class holds at every speed from walking
// pace up to V. Responses are not monotonic in speed (wheelbase filtering), so the search scans
// a grid and refines the first failure; faster windows that pass again are reported, never
// offered as the limit.
//
// The stage stands on core/ alone: the vehicle models reach it through ResponseModel, which the
// composing layer (pipeline/) implements with vehicle_response.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/artefact.h"
#include "core/enum_names.h"
#include "core/roughness.h"
#include "core/track.h"
#include "speeds/criteria.h"
#include "speeds/kinematic.h"
#include "speeds/vehicle_class.h"

namespace trackride::speeds {

// A track input: the roughness law of one quantity, S(Omega) = A shape(Omega) (eq 3.32-3.33),
// Omega in cycles/m, one-sided, A in m^2 (cycles/m)^(n-1).
struct TrackInput {
  Quantity quantity = Quantity::kVerticalProfile;
  RoughnessLaw law = RoughnessLaw::kPower;
  double a = 0;
  double n = 0;
  std::optional<double> break_cpm;  // kBroken
  std::string Describe() const;     // "vertical_profile A = 5e-08 m^2 (cycles/m)^3, n = 4"
};

// A one-third-octave band of the responses (base-10, labelled by its nominal centre).
struct BandInfo {
  double nominal_hz = 0;
  double centre_hz = 0;
};

// The rms acceleration of one output point at one speed: per band (eq 4.1) and over all bands.
struct OutputRms {
  std::vector<double> band_rms;  // [m/s^2, or rad/s^2 for a rotation]
  double total_rms = 0;
};

// A model's response at one speed: every output's rms, or, where a mode grows at that speed
// (hunting above a critical speed, §5.4), no response at all.
struct ModelResponse {
  std::vector<OutputRms> outputs;
  std::optional<double> unstable_hz;  // the growing mode's frequency; outputs empty then
};

// What the search needs of a vehicle model.
class ResponseModel {
 public:
  virtual ~ResponseModel() = default;
  virtual const std::string& vehicle() const = 0;
  virtual Quantity input_quantity() const = 0;
  virtual const std::vector<std::string>& output_names() const = 0;
  virtual bool output_is_translation(std::size_t i) const = 0;  // false: a rotation (rad)
  virtual const std::vector<BandInfo>& bands() const = 0;
  // true if every rms scales exactly as sqrt(A) (a linear model): A_max(V) then follows in
  // closed form. false for a model with flange contact (describing function).
  virtual bool linear() const = 0;
  // The rms accelerations of every output at speed_mps [m/s] for the input (eq 2.62-2.63,
  // 3.37-3.38, 4.1), or the growing mode where the model is unstable at that speed. Throws
  // InputError if it cannot be computed or trusted.
  virtual ModelResponse Evaluate(double speed_mps, const TrackInput& input) const = 0;
};

// The models of one class.
struct ClassModels {
  const ResponseModel* vertical = nullptr;
  const ResponseModel* lateral = nullptr;
};

// A roughness as the search uses it: the fitted input and the inputs at the conservative end
// of its uncertainty (A at the upper end of its 95 % interval, with n and, where n was fitted,
// with each end of n's interval).
struct Roughness {
  TrackInput fitted;
  std::vector<TrackInput> upper;
  std::string source;  // "fits.json: vertical_profile [gradient]" or "--input"
  bool estimated = false;
  std::string estimated_from;
  FitQuality quality = FitQuality::kGood;
  bool plausible = true;
  std::vector<std::string> quality_reasons;
};
Roughness RoughnessFromFit(const RoughnessFit& f, const std::string& file);
// A design-study input, taken as exact (no interval); `source` says where it was given (the
// command's option), as rows and messages show it.
Roughness RoughnessFromDesign(const TrackInput& t, const std::string& source = "design");

struct SearchOptions {
  double min_speed_mph = 2;      // walking pace
  double max_speed_mph = 40;     // the scan's end
  double step_mph = 0.25;        // grid
  double refine_mph = 0.01;      // resolution of the first failure
  double amax_step_mph = 1;      // A_max(V) table
  // 0.5 <= min < max <= kMaxMineVehicleSpeed_mph, 0 < refine <= step <= 1, step and min multiples
  // of refine, step <= amax_step <= 10; ValueError naming the field ("refine_mph").
  void Validate() const;
  Json ToJson() const;
};

// Which criterion a check applies and where.
enum class CriterionKind { kRide, kWheelClimb, kWheelLift };
inline constexpr auto kCriterionNames =
    MakeEnumNames<CriterionKind>({{CriterionKind::kRide, "ride"},
                                  {CriterionKind::kWheelClimb, "wheel_climb"},
                                  {CriterionKind::kWheelLift, "wheel_lift"}});

struct Check {
  CriterionKind kind = CriterionKind::kRide;
  std::string name;    // the occupant's or wheel's name
  ModelPlane model = ModelPlane::kVertical;
  std::string output;
  std::size_t output_index = 0;
  // ride
  Role role = Role::kPassenger;
  RideAxis axis = RideAxis::kZ;
  Exposure exposure;
  std::vector<double> band_limit_mps2;  // per band of the model
  // wheels
  double force_mass_kg = 0, wheel_load_n = 0;
};

// The margin of a check at one speed: min over its limits of limit / value (>= 1 passes).
struct Margin {
  double margin = 0;
  bool unstable = false;          // the model is unstable at this speed (margin 0, freq_hz the mode's)
  std::optional<double> band_hz;  // ride: the nominal centre of the band with the least margin
  double freq_hz = 0;             // wheels: centre of the band of largest rms (eq 4.26)
  double value = 0;               // ride: rms [m/s^2]; wheels: Q/P or Delta P/P
  double limit = 0;
};

// The limit of one check at one input.
struct SpeedLimit {
  bool below_min = false;         // fails at walking pace: no speed
  bool at_max = false;            // passes up to the scan's end: at least max_speed_mph
  double speed_mph = 0;           // permissible (below_min: 0)
  Margin at_limit;                // at the permissible speed (the governing band, its margin)
  // The check's output at the permissible speed (at walking pace when below_min): rms per band
  // of the model [m/s^2], and over all bands.
  std::vector<double> band_rms_at_limit;
  double total_rms_at_limit = 0;
  std::optional<Margin> at_failure;  // at the first failing speed (speed_mph + refine)
  std::vector<std::array<double, 2>> passing_windows_mph;  // faster speeds that pass again
};

struct CheckResult {
  Check check;
  SpeedLimit at_fitted;
  SpeedLimit conservative;  // the lowest over Roughness::upper
  std::string input;        // TrackInput::Describe() of the fitted input
  std::vector<BandInfo> bands;  // of the check's model
  std::vector<std::string> flags;  // ESTIMATED, POOR FIT, DOUBTFUL FIT, IMPLAUSIBLE
  // A_max(V) for a ride check: the largest A at which the ride is acceptable at V, at the
  // fitted n (eq 4.1 with rms proportional to sqrt(A) for a linear model).
  struct AmaxRow {
    double speed_mph = 0;
    double a_max = 0;
    double band_hz = 0;
  };
  std::vector<AmaxRow> amax;
  double amax_n = 0;  // the exponent A_max is for
  std::string amax_unit;
};

struct ClassResult {
  VehicleClass vehicle_class;
  std::vector<CheckResult> checks;
  // The class's permissible speed: the lowest conservative limit over its checks; none (and
  // `gap` says why) if an input is missing or a kinematic limit fails.
  std::optional<double> permissible_mph;
  std::optional<double> at_fitted_mph;
  std::size_t governing_check = 0;
  bool below_min = false, at_max = false;
  std::vector<std::string> flags;
  std::string gap;  // why there is no speed (empty if there is one)
  std::vector<KinematicResult> kinematic;
};

// Builds the checks of a class against its models and the criteria: every output named must
// exist in its model and an occupant's must be a translation. Throws InputError naming the
// class file and line.
std::vector<Check> BuildChecks(const VehicleClass& c, const ClassModels& m, const CriteriaSet& criteria);

// The margin of a check from the rms of its model's outputs (eq 4.1, 4.20-4.29); 0 where the
// model is unstable.
Margin CheckMargin(const Check& check, const ModelResponse& response, const std::vector<BandInfo>& bands,
                   const CriteriaSet& criteria);

// The search for one class. `inputs` holds the roughness of each quantity the road has (where
// a quantity has several, e.g. two records of the vertical profile, each check takes the one
// that gives it the lower speed); a model whose quantity is missing leaves the class without a
// speed (gap), never a speed that ignores it. Kinematic results are attached by the caller.
ClassResult SearchClass(const VehicleClass& c, const ClassModels& m, const std::vector<Roughness>& inputs,
                        const CriteriaSet& criteria, const SearchOptions& o);

// The limit of one check at one input over the scan: grid of step_mph from min_speed_mph,
// the first failure refined to refine_mph (exposed for the tests).
SpeedLimit SearchLimit(const ResponseModel& model, const Check& check, const TrackInput& input,
                       const CriteriaSet& criteria, const SearchOptions& o);

// Applies a class's kinematic results: any exceedance removes the class's speed (gap) and
// adds the KINEMATIC flag.
void ApplyKinematic(ClassResult& r, std::vector<KinematicResult> kinematic);

}  // namespace trackride::speeds
