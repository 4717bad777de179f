// Vehicles as data: rigid bodies, wheel inputs, springs/dampers, wheelsets and output points,
// read from a TOML file (docs/vehicles.md) and assembled into the linear system of eq 2.33,
// extended by an s^2 term on the track side (an inertance ending on an input, docs/vehicles.md):
//   (M s^2 + L(V) s + K) q = (E s^2 + C s + D) T(s) u,   T_i(s) = exp(-s l_i / V).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/enum_names.h"

namespace trackride::vehicle_response {

enum class Plane { kVertical, kLateral };
inline constexpr auto kPlaneNames =
    MakeEnumNames<Plane>({{Plane::kVertical, "vertical"}, {Plane::kLateral, "lateral"}});

// Degrees of freedom a body may carry. Vertical plane: bounce z [m] (always), pitch theta [rad]
// (nose-up positive) if it has a pitch inertia. Lateral plane: sway y [m] (always), yaw psi [rad]
// and roll phi [rad] if it has those inertias. A point x ahead of and h above the body centre
// moves z + x*theta (vertical), y + x*psi + h*phi (lateral).
enum class DofKind { kBounce, kPitch, kSway, kYaw, kRoll };
inline constexpr auto kDofKindNames = MakeEnumNames<DofKind>({{DofKind::kBounce, "bounce"},
                                                              {DofKind::kPitch, "pitch"},
                                                              {DofKind::kSway, "sway"},
                                                              {DofKind::kYaw, "yaw"},
                                                              {DofKind::kRoll, "roll"}});

struct Body {
  std::string name;
  double mass_kg = 0;
  double pitch_inertia_kgm2 = 0;  // 0: no pitch DOF
  double yaw_inertia_kgm2 = 0;    // 0: no yaw DOF
  double roll_inertia_kgm2 = 0;   // 0: no roll DOF
  // Non-empty: the body's centre follows this input exactly (no bounce or sway DOF; mass_kg is
  // then 0, its translational inertia being carried by the track), and it carries only its
  // rotations, e.g. the unit train's car-body rolling over the track (eq 7.4).
  std::string centre_input;
  int line = 0;                   // line in the vehicle file, for messages
};

// A wheel (or wheelset) input: the track quantity u delayed by distance_m / V (eq 2.30-2.32).
struct WheelInput {
  std::string name;
  double distance_m = 0;  // behind the leading input (>= 0)
  // Track resilience in series with every spring attached to this input (thesis §2.4.1, §6.2.1:
  // "a reduction of these stiffnesses"): k_eq = k k_t / (k + k_t). 0 = rigid track.
  double track_stiffness_n_per_m = 0;
  int line = 0;
};

// One end of an element: a point on a body, an input, or the fixed ground.
struct Endpoint {
  std::string target;  // body name, input name, or "ground"
  double x_m = 0;      // ahead of the body centre
  double h_m = 0;      // above the body centre (lateral plane, roll)
};

// Direction an element acts in: translational along the plane's axis (vertical or lateral), or
// rotational about pitch, yaw or roll (then stiffness in N m/rad, damping in N m s/rad).
enum class Direction { kTranslational, kPitch, kYaw, kRoll };
inline constexpr auto kDirectionNames =
    MakeEnumNames<Direction>({{Direction::kTranslational, "translational"},
                              {Direction::kPitch, "pitch"},
                              {Direction::kYaw, "yaw"},
                              {Direction::kRoll, "roll"}});

struct Element {
  std::string name;
  Endpoint from, to;
  Direction direction = Direction::kTranslational;
  double stiffness = 0;  // N/m or N m/rad
  double damping = 0;    // N s/m or N m s/rad
  // Inertance b [kg, or kg m^2 for a rotational element]: a force b (a_from - a_to) on the
  // relative acceleration (kinetic energy b delta'^2 / 2), e.g. a body that a lever or a rigid
  // link ties to this point. Adds b g g^T to M, and -b g g_u^T to E where it ends on an input.
  double inertance = 0;
  int line = 0;
};

// A wheelset (or pair of independently rotating wheels) in the lateral plane, on a body with sway
// and yaw (eq 5.1-5.2, 2.24-2.25). Its sway is the body's lateral motion at x_m, its yaw the body's.
struct Wheelset {
  std::string name;
  std::string body;
  double x_m = 0;
  std::string input;          // the lateral alignment input it runs on
  double axle_load_n = 0;     // W
  double f11_n = 0;           // longitudinal creep coefficient (0: independently rotating)
  double f22_n = 0;           // lateral creep coefficient
  double conicity = 0;        // lambda_0
  double rolling_radius_m = 0;  // r_0
  double semi_gauge_m = 0;      // a
  double kg_tread_n_per_m = 0;  // K_gt (eq 5.4)
  double kg_flange_n_per_m = 0;  // K_gf (eq 5.3); 0 = no flange contact modelled
  double flange_clearance_m = 0;  // delta (eq 5.5-5.15)
  int line = 0;
};

enum class OutputDirection { kVertical, kPitch, kLateral, kYaw, kRoll };
inline constexpr auto kOutputDirectionNames =
    MakeEnumNames<OutputDirection>({{OutputDirection::kVertical, "vertical"},
                                    {OutputDirection::kPitch, "pitch"},
                                    {OutputDirection::kLateral, "lateral"},
                                    {OutputDirection::kYaw, "yaw"},
                                    {OutputDirection::kRoll, "roll"}});

// A named output: a point on a body, or a wheel input itself (a wheel that follows the rail).
struct OutputPoint {
  std::string name;
  std::string body;   // empty if `input` is set
  std::string input;  // the wheel follows this input exactly (rigid track)
  double x_m = 0, h_m = 0;
  OutputDirection direction = OutputDirection::kVertical;
  // For the derailment criteria (eq 4.24-4.29): the mass whose acceleration makes the force
  // (m of a pair of wheels for Q, effective mass m_e for Delta P) and the nominal wheel load P.
  double force_mass_kg = 0;
  double wheel_load_n = 0;
  int line = 0;
};

// A resonance the thesis reports for this vehicle (Tables 6.1, 7.1, 8.1, 8.2), for validation.
struct ThesisResonance {
  std::string table;    // "8.1"
  std::string label;    // "Car-body pitch"
  std::string dof;      // "car_body.pitch": the DOF whose mode it is
  std::optional<double> freq_hz;  // nullopt where the thesis prints "-"
  std::string note;     // the reason where the model and the table differ
};

struct Vehicle {
  std::string name;
  std::string description;
  std::string source;  // thesis section / equations
  std::string file;    // path as given (for messages)
  Plane plane = Plane::kVertical;
  std::string input_quantity = "vertical_profile";  // what u is
  std::vector<Body> bodies;
  std::vector<WheelInput> inputs;
  std::vector<Element> elements;
  std::vector<Wheelset> wheelsets;
  std::vector<OutputPoint> outputs;
  std::vector<ThesisResonance> thesis_resonances;
};

// Reads a vehicle file. Throws trackride::InputError naming file, line, element and what was
// expected for a malformed file (unknown key, missing value, zero mass, an element joined to a
// body that does not exist, an output on no body...). `display_path` is used in messages.
Vehicle LoadVehicleFile(const std::string& path, const std::string& display_path);
// The same from text (the bytes ReadVehicleFileText gives, or a test's).
Vehicle ParseVehicleToml(const std::string& text, const std::string& display_path);
// A vehicle file's bytes; throws InputError naming `display_path` if it cannot be read.
std::string ReadVehicleFileText(const std::string& path, const std::string& display_path);

struct Dof {
  std::string name;  // "car_body.pitch"
  int body = 0;
  DofKind kind = DofKind::kBounce;
  std::string unit;  // "m" or "rad"
};

struct OutputRow {
  std::string name;
  std::string unit;  // of the displacement: "m" or "rad"
  Eigen::RowVectorXd q;  // coefficients on q (1 x n)
  Eigen::RowVectorXd u;  // coefficients on the delayed inputs (1 x p)
  double force_mass_kg = 0, wheel_load_n = 0;
};

// Describing-function data of one wheelset with flange contact (eq 5.5-5.15).
struct FlangeContact {
  std::string name;
  Eigen::VectorXd g;  // gradient of the wheelset's sway on q (n)
  int input = 0;
  double kg_tread = 0, kg_flange = 0, clearance_m = 0;
};

// Eq 2.33 in matrices. Sizes: n DOFs, p inputs. M, L0, L1, K: n x n; E, C, D: n x p (E is
// zero unless an inertance ends on an input).
// L(V) = L0 + L1 / V (creep damping, eq 2.24-2.25). K and D hold the tread gravitational
// stiffness; flange contact adds (N(B) - K_gt) g g^T to K and (N - K_gt) g to column `input` of D.
struct LinearSystem {
  std::string vehicle;
  Plane plane = Plane::kVertical;
  std::vector<Dof> dofs;
  std::vector<std::string> input_names;
  std::vector<double> input_distance_m;  // l_i (p)
  Eigen::MatrixXd M, L0, L1, K, E, C, D;
  std::vector<OutputRow> outputs;
  std::vector<FlangeContact> flanges;

  int n() const { return static_cast<int>(dofs.size()); }
  int p() const { return static_cast<int>(input_names.size()); }
  bool SpeedDependent() const { return L1.size() > 0 && L1.cwiseAbs().maxCoeff() > 0; }
};

// Assembles eq 2.33 from the parts. Throws InputError (file, line, element) where the parts do
// not make a system: an offset on a body without the rotation it needs, an element whose two
// ends are the same, a DOF with no stiffness at all (singular K: the body floats).
LinearSystem Assemble(const Vehicle& v);

}  // namespace trackride::vehicle_response
