// The inertance element (docs/vehicles.md, [[element]] inertance): against closed forms of
// small systems, and its misuse.
#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/units.h"
#include "vehicle_response/response.h"
#include "vehicle_response/vehicle.h"
#include "test_util.h"

namespace trackride::vehicle_response {
namespace {

using ::testing::HasSubstr;
using testing::ErrorOf;


std::string Num(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

// A mass on a spring and damper to a wheel, with an inertance b from the mass to `to`.
std::string OneDofWithInertance(double m, double k, double c, double b, const std::string& to = "ground") {
  return "[vehicle]\nname = \"one\"\nplane = \"vertical\"\n"
         "[[body]]\nname = \"mass\"\nmass_kg = " + Num(m) + "\n"
         "[[input]]\nname = \"wheel\"\ndistance_m = 0\n"
         "[[element]]\nname = \"suspension\"\nfrom = \"mass\"\nto = \"wheel\"\nstiffness = " + Num(k) +
         "\ndamping = " + Num(c) + "\n"
         "[[element]]\nname = \"lever\"\nfrom = \"mass\"\nto = \"" + to + "\"\ninertance = " + Num(b) + "\n"
         "[[output]]\nname = \"mass\"\nbody = \"mass\"\n";
}

TEST(Inertance, OneDofTransferFunctionIsThatOfTheAddedMass) {
  const double m = 500, k = 2e5, c = 2000, b = 300;
  const LinearSystem s = Assemble(ParseVehicleToml(OneDofWithInertance(m, k, c, b), "one.toml"));
  ASSERT_EQ(s.n(), 1);
  std::vector<double> f;
  for (double x = 0.1; x < 20; x += 0.37) f.push_back(x);
  const Eigen::MatrixXcd h = ResponseCache(s, f).Outputs(5.0);
  for (std::size_t i = 0; i < f.size(); ++i) {
    const double w = kTwoPi * f[i];
    // (m + b) z'' + c z' + k z = c u' + k u
    const Complex expect = Complex(k, w * c) / Complex(k - (m + b) * w * w, w * c);
    EXPECT_NEAR(std::abs(h(0, static_cast<long>(i))), std::abs(expect), 1e-12 * std::abs(expect));
    EXPECT_NEAR(std::arg(h(0, static_cast<long>(i))), std::arg(expect), 1e-12);
  }
  const ModesResult r = ComputeModes(s);
  ASSERT_EQ(r.modes.size(), 1u);
  EXPECT_NEAR(r.modes[0].undamped_hz, std::sqrt(k / (m + b)) / kTwoPi, 1e-9);
}

TEST(Inertance, OneDofStepResponseIsTheUndampedCosine) {
  // Undamped, wn = sqrt(k/(m + b)). To ground: q = h (1 - cos(wn t)). To the wheel the step's
  // acceleration is an impulse of velocity: (m + b) q' jumps by b h, so q = h (1 - m/(m + b)
  // cos(wn t)), at t = 0+ already h b/(m + b).
  const double m = 500, k = 2e5, b = 300, h = 0.01;
  for (const std::string to : {"ground", "wheel"}) {
    SCOPED_TRACE(to);
    const LinearSystem s = Assemble(ParseVehicleToml(OneDofWithInertance(m, k, 0, b, to), "one.toml"));
    StepOptions o;
    o.height_m = h;
    o.duration_s = 0.5;
    o.dt_s = 1e-4;
    const StepResponse r = ComputeStepResponse(s, o);
    const double wn = std::sqrt(k / (m + b));
    const double share = to == "wheel" ? b / (m + b) : 0.0;
    EXPECT_NEAR(r.outputs(0, 0), h * share, 1e-15);
    for (std::size_t i = 0; i < r.t_s.size(); i += 97) {
      EXPECT_NEAR(r.outputs(0, static_cast<long>(i)), h * (1 - (1 - share) * std::cos(wn * r.t_s[i])), 1e-8)
          << r.t_s[i];
    }
  }
}

TEST(Inertance, AtAnOffsetItCouplesBounceAndPitchAsTheKineticEnergySays) {
  // A bar (m, I) on springs k at +-l to one wheel position, an inertance b at x ahead of its
  // centre to ground: T = (m z'^2 + I th'^2 + b (z' + x th')^2) / 2, V = k((z + l th)^2 + (z - l th)^2) / 2.
  const double m = 1000, I = 800, k = 3e5, l = 1.2, b = 400, x = -0.7;
  const std::string t =
      "[vehicle]\nname = \"bar\"\nplane = \"vertical\"\n"
      "[[body]]\nname = \"bar\"\nmass_kg = " + Num(m) + "\npitch_inertia_kgm2 = " + Num(I) + "\n"
      "[[input]]\nname = \"wheel\"\ndistance_m = 0\n"
      "[[element]]\nname = \"front\"\nfrom = \"bar\"\nfrom_x_m = " + Num(l) + "\nto = \"wheel\"\nstiffness = " + Num(k) + "\n"
      "[[element]]\nname = \"rear\"\nfrom = \"bar\"\nfrom_x_m = " + Num(-l) + "\nto = \"wheel\"\nstiffness = " + Num(k) + "\n"
      "[[element]]\nname = \"lever\"\nfrom = \"bar\"\nfrom_x_m = " + Num(x) + "\nto = \"ground\"\ninertance = " + Num(b) + "\n"
      "[[output]]\nname = \"c\"\nbody = \"bar\"\n";
  const LinearSystem s = Assemble(ParseVehicleToml(t, "bar.toml"));
  ASSERT_EQ(s.n(), 2);
  // det(K - w^2 M) = 0 with M = [[m + b, b x], [b x, I + b x^2]], K = diag(2k, 2k l^2).
  const double a2 = (m + b) * (I + b * x * x) - b * b * x * x;
  const double a1 = -(2 * k * (I + b * x * x) + 2 * k * l * l * (m + b));
  const double a0 = 4 * k * k * l * l;
  const double disc = std::sqrt(a1 * a1 - 4 * a2 * a0);
  const double f_lo = std::sqrt((-a1 - disc) / (2 * a2)) / kTwoPi, f_hi = std::sqrt((-a1 + disc) / (2 * a2)) / kTwoPi;
  const ModesResult r = ComputeModes(s);
  ASSERT_EQ(r.modes.size(), 2u);
  const double g_lo = std::min(r.modes[0].undamped_hz, r.modes[1].undamped_hz);
  const double g_hi = std::max(r.modes[0].undamped_hz, r.modes[1].undamped_hz);
  EXPECT_NEAR(g_lo, f_lo, 1e-9 * f_lo);
  EXPECT_NEAR(g_hi, f_hi, 1e-9 * f_hi);
  // A uniform lift: an inertance to ground carries no static force, the bar follows exactly.
  const Eigen::MatrixXcd h = ResponseCache(s, {1e-5}).Outputs(5.0);
  EXPECT_NEAR(std::abs(h(0, 0)), 1.0, 1e-9);
}

// The same with the inertance from the mass to its wheel:
// m q'' + b (q'' - u'') + c (q' - u') + k (q - u) = 0, the s^2 term on the track side (E).
std::string OneDofWithInertanceToTheWheel(double m, double k, double c, double b) {
  return OneDofWithInertance(m, k, c, b, "wheel");
}

TEST(Inertance, OnAnInputGivesTheTrackSideAccelerationTerm) {
  const double m = 500, k = 2e5, c = 2000, b = 300;
  const LinearSystem s = Assemble(ParseVehicleToml(OneDofWithInertanceToTheWheel(m, k, c, b), "one.toml"));
  ASSERT_EQ(s.n(), 1);
  EXPECT_DOUBLE_EQ(s.M(0, 0), m + b);
  EXPECT_DOUBLE_EQ(s.E(0, 0), b);
  std::vector<double> f;
  for (double x = 0.1; x < 20; x += 0.37) f.push_back(x);
  const Eigen::MatrixXcd h = ResponseCache(s, f).Outputs(5.0);
  for (std::size_t i = 0; i < f.size(); ++i) {
    const double w = kTwoPi * f[i];
    const Complex expect = Complex(k - b * w * w, w * c) / Complex(k - (m + b) * w * w, w * c);
    EXPECT_NEAR(std::abs(h(0, static_cast<long>(i))), std::abs(expect), 1e-12 * std::abs(expect));
    EXPECT_NEAR(std::arg(h(0, static_cast<long>(i))), std::arg(expect), 1e-12);
  }
  // The direct solve (no factor reuse) agrees.
  EXPECT_NEAR(std::abs(SolveDirect(s, 3.3, 5.0)(0) - ResponseCache(s, {3.3}).Dofs(5.0)(0, 0)), 0, 1e-14);
}

// A body whose centre follows the wheel, with roll inertia J only, and a lateral spring k from a
// point h above its centre to ground: J phi'' + k h^2 phi = -k h u. The point at h moves u + h phi.
TEST(CentreOnInput, ABodyThatOnlyRollsHasTheClosedFormOfItsPendulum) {
  const double j = 260, k = 4e5, h = 0.5;
  const std::string t =
      "[vehicle]\nname = \"roller\"\nplane = \"lateral\"\n"
      "[[body]]\nname = \"body\"\ncentre_on_input = \"track\"\nroll_inertia_kgm2 = " + Num(j) + "\n"
      "[[input]]\nname = \"track\"\ndistance_m = 0\n"
      "[[element]]\nname = \"spring\"\nfrom = \"body\"\nfrom_h_m = " + Num(h) + "\nto = \"ground\"\nstiffness = " + Num(k) + "\n"
      "[[output]]\nname = \"top\"\nbody = \"body\"\nh_m = " + Num(h) + "\n"
      "[[output]]\nname = \"roll\"\nbody = \"body\"\ndirection = \"roll\"\n";
  const LinearSystem s = Assemble(ParseVehicleToml(t, "roller.toml"));
  ASSERT_EQ(s.n(), 1);
  EXPECT_EQ(s.dofs[0].name, "body.roll");
  std::vector<double> f{0.2, 1.0, 3.0, 7.5, 15.0};
  const Eigen::MatrixXcd hh = ResponseCache(s, f).Outputs(3.0);
  for (std::size_t i = 0; i < f.size(); ++i) {
    const double w = kTwoPi * f[i];
    const double roll = -k * h / (k * h * h - j * w * w);
    EXPECT_NEAR(hh(1, static_cast<long>(i)).real(), roll, 1e-12 * std::abs(roll));
    EXPECT_NEAR(hh(0, static_cast<long>(i)).real(), 1 + h * roll, 1e-12 * std::abs(1 + h * roll));
    EXPECT_NEAR(hh(0, static_cast<long>(i)).imag(), 0, 1e-12);
  }
  const ModesResult r = ComputeModes(s);
  ASSERT_EQ(r.modes.size(), 1u);
  EXPECT_NEAR(r.modes[0].undamped_hz, std::sqrt(k * h * h / j) / kTwoPi, 1e-9);
}

std::string CentreOnInputError(const std::string& body_keys, const std::string& extra = "") {
  return ErrorOf("[vehicle]\nname = \"v\"\nplane = \"lateral\"\n"
                 "[[body]]\nname = \"cab\"\nmass_kg = 1000\nyaw_inertia_kgm2 = 300\n"
                 "[[body]]\nname = \"car\"\n" + body_keys +
                 "[[input]]\nname = \"rail\"\ndistance_m = 0\n"
                 "[[element]]\nname = \"s\"\nfrom = \"cab\"\nto = \"rail\"\nstiffness = 1e5\n"
                 "[[element]]\nname = \"y\"\nfrom = \"cab\"\nto = \"ground\"\ndirection = \"yaw\"\nstiffness = 1e5\n"
                 "[[element]]\nname = \"r\"\nfrom = \"car\"\nto = \"ground\"\ndirection = \"roll\"\nstiffness = 1e5\n" +
                 extra + "[[output]]\nname = \"o\"\nbody = \"cab\"\n");
}

TEST(CentreOnInput, MisuseIsRejectedNamingTheBody) {
  EXPECT_THAT(CentreOnInputError("centre_on_input = \"rail\"\nroll_inertia_kgm2 = 100\n"), "no error");
  EXPECT_THAT(CentreOnInputError("centre_on_input = \"rail\"\nmass_kg = 100\nroll_inertia_kgm2 = 100\n"),
              HasSubstr("bad.toml:11:11: body car.mass_kg: a body whose centre follows an input"));
  EXPECT_THAT(CentreOnInputError("centre_on_input = \"rail\"\n"),
              HasSubstr("body car.centre_on_input: a body whose centre follows an input keeps only its rotations"));
  EXPECT_THAT(CentreOnInputError("centre_on_input = \"track\"\nroll_inertia_kgm2 = 100\n"),
              HasSubstr("body car.centre_on_input: \"track\" is no input of this vehicle"));
  // A wheelset needs a body with sway.
  EXPECT_THAT(CentreOnInputError("centre_on_input = \"rail\"\nroll_inertia_kgm2 = 100\nyaw_inertia_kgm2 = 100\n",
                                 "[[wheelset]]\nname = \"w\"\nbody = \"car\"\ninput = \"rail\"\naxle_load_n = 1e4\n"
                                 "creep_rule_factor = 1\nconicity = 0.2\nrolling_radius_m = 0.2\nsemi_gauge_m = 0.4\n"
                                 "kg_tread_n_per_m = 5e4\n"),
              HasSubstr("wheelset w.body: body \"car\" follows an input (centre_on_input)"));
}

TEST(Inertance, NegativeIsRejected) {
  const std::string t = "[vehicle]\nname = \"v\"\nplane = \"vertical\"\n"
                        "[[body]]\nname = \"car\"\nmass_kg = 100\n"
                        "[[input]]\nname = \"wheel\"\ndistance_m = 0\n"
                        "[[element]]\nname = \"s\"\nfrom = \"car\"\nto = \"wheel\"\nstiffness = 1e5\ninertance = -1\n"
                        "[[output]]\nname = \"o\"\nbody = \"car\"\n";
  const std::string e = ErrorOf(t);
  EXPECT_THAT(e, HasSubstr("bad.toml:15"));
  EXPECT_THAT(e, HasSubstr("element s.inertance: got"));
  EXPECT_THAT(e, HasSubstr("in [0, 1e+08]"));
}

}  // namespace
}  // namespace trackride::vehicle_response
