// The inertance element (docs/vehicles.md, [[element]] inertance): against closed forms of
// small systems, and its misuse.
#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/units.h"
#include "vehicle_response/response.h"
#include "vehicle_response/vehicle.h"

namespace trackride::vehicle_response {
namespace {

using ::testing::HasSubstr;

constexpr double kTwoPi = 2 * kPi;

std::string Num(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

// A mass on a spring and damper to a wheel, with an inertance b from the mass to ground.
std::string OneDofWithInertance(double m, double k, double c, double b) {
  return "[vehicle]\nname = \"one\"\nplane = \"vertical\"\n"
         "[[body]]\nname = \"mass\"\nmass_kg = " + Num(m) + "\n"
         "[[input]]\nname = \"wheel\"\ndistance_m = 0\n"
         "[[element]]\nname = \"suspension\"\nfrom = \"mass\"\nto = \"wheel\"\nstiffness = " + Num(k) +
         "\ndamping = " + Num(c) + "\n"
         "[[element]]\nname = \"lever\"\nfrom = \"mass\"\nto = \"ground\"\ninertance = " + Num(b) + "\n"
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
  const double m = 500, k = 2e5, b = 300, h = 0.01;
  const LinearSystem s = Assemble(ParseVehicleToml(OneDofWithInertance(m, k, 0, b), "one.toml"));
  StepOptions o;
  o.height_m = h;
  o.duration_s = 0.5;
  o.dt_s = 1e-4;
  const StepResponse r = ComputeStepResponse(s, o);
  const double wn = std::sqrt(k / (m + b));
  for (std::size_t i = 0; i < r.t_s.size(); i += 97) {
    EXPECT_NEAR(r.outputs(0, static_cast<long>(i)), h * (1 - std::cos(wn * r.t_s[i])), 1e-8) << r.t_s[i];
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

std::string ErrorOf(const std::string& toml) {
  try {
    Assemble(ParseVehicleToml(toml, "bad.toml"));
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Inertance, OnAnInputIsRejectedNamingFileLineAndElement) {
  const std::string t = "[vehicle]\nname = \"v\"\nplane = \"vertical\"\n"
                        "[[body]]\nname = \"car\"\nmass_kg = 100\n"
                        "[[input]]\nname = \"wheel\"\ndistance_m = 0\n"
                        "[[element]]\nname = \"s\"\nfrom = \"car\"\nto = \"wheel\"\nstiffness = 1e5\n"
                        "[[element]]\nname = \"lever\"\nfrom = \"car\"\nto = \"wheel\"\ninertance = 10\n"
                        "[[output]]\nname = \"o\"\nbody = \"car\"\n";
  const std::string e = ErrorOf(t);
  EXPECT_THAT(e, HasSubstr("bad.toml:15"));
  EXPECT_THAT(e, HasSubstr("element lever.inertance"));
  EXPECT_THAT(e, HasSubstr("cannot end on an input"));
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
  EXPECT_THAT(e, HasSubstr(">= 0"));
}

}  // namespace
}  // namespace trackride::vehicle_response
