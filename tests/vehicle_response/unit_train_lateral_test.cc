// The unit train's lateral cab model (thesis §7.5, eq 7.2-7.5; docs/vehicles.md): its
// assembly against eq 7.2-7.4 written out with the errata, its static gain, and its kinematic
// sway-yaw mode against Klingel's formula for a rigid two-axle truck.
#include <cmath>

#include <Eigen/LU>
#include <gtest/gtest.h>

#include "core/units.h"
#include "vehicle_response/catalogue.h"
#include "vehicle_response/response.h"
#include "test_util.h"

namespace trackride::vehicle_response {
namespace {


// The parameter list after eq 7.4, eq 5.4 and eq 7.5.
constexpr double kM = 1060, kIzz = 350, kIb = 7000, kJ = 260, kK = 4e5, kKr = 4e5, kCr = 9e3, kH = 0.5,
                 kB = 0.5, kB5 = 0.24, kB8 = 2.25, kA = 0.356, kA1 = 0.38, kR0 = 0.178, kLambda = 0.2,
                 kW = 18000;

int Index(const LinearSystem& s, const std::string& dof) {
  for (int i = 0; i < s.n(); ++i) {
    if (s.dofs[static_cast<std::size_t>(i)].name == dof) return i;
  }
  ADD_FAILURE() << "no DOF " << dof;
  return 0;
}

TEST(UnitTrainLateral, AssemblesEq72To74WithTheErrata) {
  const LinearSystem s = Assemble(LoadVehicle("unit_train_cab_lateral"));
  ASSERT_EQ(s.n(), 3);
  ASSERT_EQ(s.p(), 3);
  const int y = Index(s, "cab.sway"), psi = Index(s, "cab.yaw"), phi = Index(s, "car_body.roll");
  const double kg = 5 * kW, f = 1000 * std::pow(kW, 2.0 / 3.0);  // eq 5.4, eq 7.5
  const double ib = kIb / (kB8 * kB8);
  // Eq 7.2-7.4 with b1 = b2 = b, their terms as printed plus (marked) what the errata add:
  // erratum 22 the cross term of the car-body's yaw, erratum 19 the wheelsets' lateral forces
  // acting at +-b about the cab's centre, erratum 23 the secondary spring's own terms.
  Eigen::Matrix3d m, l, k;
  m.setZero();
  l.setZero();
  k.setZero();
  m(y, y) = kM + ib;
  m(psi, psi) = kIzz + kIb * (kB5 / kB8) * (kB5 / kB8);
  m(y, psi) = m(psi, y) = -ib * kB5;  // erratum 22
  m(phi, phi) = kJ;
  const double v = MphToMps(7);
  l(y, y) = 4 * f / v;
  l(psi, psi) = 4 * f * kA * kA / v + 4 * f * kB * kB / v;  // + erratum 19
  l(phi, phi) = 2 * kCr * kA1 * kA1;
  k(y, y) = 2 * kg + kK;                                    // + erratum 23
  k(y, psi) = -4 * f - kK * kB5;                            // + erratum 23
  k(psi, y) = 4 * f * kA * kLambda / kR0 - kK * kB5;        // + erratum 23
  k(psi, psi) = 2 * kg * kB * kB + kK * kB5 * kB5;          // + errata 19, 23
  k(y, phi) = k(phi, y) = -kK * kH;
  k(psi, phi) = k(phi, psi) = kK * kH * kB5;
  k(phi, phi) = 2 * kKr * kA1 * kA1 + kK * kH * kH;         // + erratum 23
  EXPECT_LT((s.M - m).norm(), 1e-9 * m.norm());
  EXPECT_LT((s.L0 + s.L1 / v - l).norm(), 1e-9 * l.norm());
  EXPECT_LT((s.K - k).norm(), 1e-9 * k.norm());
  // Right-hand side: front and rear wheelsets (eq 7.2-7.3, plus the moment +-b K_g of erratum
  // 19), and the track under the car-body's centre (erratum 24) through K; the car-body's yaw
  // inertia is about a centre fixed in space (eq 7.2-7.3), so nothing acts through E.
  const double steer = 2 * f * kA * kLambda / kR0;
  Eigen::Matrix3d d, e;
  d.setZero();
  e.setZero();
  d(y, 0) = kg;
  d(psi, 0) = steer + kg * kB;
  d(y, 1) = kg;
  d(psi, 1) = steer - kg * kB;
  d(y, 2) = kK;
  d(psi, 2) = -kK * kB5;
  d(phi, 2) = -kK * kH;
  EXPECT_LT((s.D - d).norm(), 1e-9 * d.norm());
  EXPECT_EQ(s.E.norm(), 0.0);
  EXPECT_LT(s.C.norm(), 1e-12);
}

TEST(UnitTrainLateral, EveryOutputFollowsAUniformShiftOfTheTrackExactly) {
  // At s = 0 (no delays, no creep damping): K q = D 1 for a unit shift of every input; each
  // lateral output must move by 1 and each rotation by 0, to rounding.
  const LinearSystem s = Assemble(LoadVehicle("unit_train_cab_lateral"));
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(s.p());
  const Eigen::VectorXd q = s.K.fullPivLu().solve(s.D * ones);
  for (const OutputRow& o : s.outputs) {
    const double expect = o.unit == "m" ? 1.0 : 0.0;  // a shift moves, never turns
    EXPECT_NEAR(o.q.dot(q) + o.u.dot(ones), expect, 1e-12) << o.name;
  }
}

TEST(UnitTrainLateral, TheCabsResponseRollsOffAboveItsModes) {
  // With no input through E or C, far above the modes (omega^2 M >> omega L, K) each output's
  // |H| tends to |g M^-1 D T| / omega^2 <= sum_i |(g M^-1 D)_i| / omega^2. At 1 and 2 kHz the
  // creep damping (4 f22 / V = 8.8e5 N s/m at 7 mph against omega M = 1.5e7 N s/m) changes it
  // by under 6 %: 1.2 bounds it. The cab must not follow the track's acceleration.
  const LinearSystem s = Assemble(LoadVehicle("unit_train_cab_lateral"));
  const double v = MphToMps(7);
  const Eigen::MatrixXd minv_d = s.M.inverse() * s.D;
  const Eigen::MatrixXcd h = ResponseCache(s, {1000.0, 2000.0}, v).Outputs(v);
  for (std::size_t o = 0; o < s.outputs.size(); ++o) {
    const double gain = (s.outputs[o].q * minv_d).cwiseAbs().sum();
    for (int k = 0; k < 2; ++k) {
      const double w = 2 * kPi * (k == 0 ? 1000.0 : 2000.0);
      EXPECT_LE(std::abs(h(static_cast<long>(o), k)), 1.2 * gain / (w * w)) << s.outputs[o].name << " " << k;
    }
  }
}

// Lowest oscillatory mode at speed v, with the creep coefficients scaled by `factor`.
Mode SwayYawMode(double factor, double v) {
  Vehicle veh = LoadVehicle("unit_train_cab_lateral");
  for (Wheelset& w : veh.wheelsets) {
    w.f11_n *= factor;
    w.f22_n *= factor;
  }
  const ModesResult r = ComputeModes(Assemble(veh), v);
  for (const Mode& m : r.modes) {
    if (m.oscillatory) return m;  // oscillatory modes come first, by frequency
  }
  ADD_FAILURE() << "no oscillatory mode";
  return {};
}

TEST(UnitTrainLateral, SwayYawModeTendsToKlingelsRigidTruckFrequency) {
  // With creep forces large against inertia and springs the two wheelsets roll without slip:
  // y' = V psi and (f11 a^2 + f22 b^2) psi' = -(f11 a lambda0/r0) V y, so for f11 = f22
  // omega = V sqrt(lambda0 / (r0 a (1 + b^2/a^2))) (Klingel's formula for a rigid truck). The
  // inertia and spring terms perturb it at order 1/f: the error must fall tenfold per decade.
  const double v = MphToMps(7);
  const double klingel = v * std::sqrt(kLambda / (kR0 * kA * (1 + kB * kB / (kA * kA)))) / kTwoPi;
  double prev = 0;
  for (double factor : {10.0, 100.0, 1000.0}) {
    const double err = std::abs(SwayYawMode(factor, v).damped_hz - klingel) / klingel;
    if (prev > 0) {
      EXPECT_LT(err, 0.2 * prev) << factor;  // first order in 1/f: a factor 10, allowing 2
    }
    prev = err;
  }
  EXPECT_LT(prev, 1e-3);
  // The thesis's creep (eq 7.5) is already large: the mode is the kinematic one to a few %
  // (validation.md prints the value), the "sharp peak at a very low frequency" of §7.5.4.
  const Mode m = SwayYawMode(1, v);
  EXPECT_NEAR(m.damped_hz, klingel, 0.05 * klingel);
  EXPECT_LT(m.damped_hz, 1.0);
}

TEST(UnitTrainLateral, TheSwayYawModeScalesWithSpeed) {
  // Kinematic: a fixed wavelength, so the frequency is proportional to V at large creep.
  const double f7 = SwayYawMode(1000, MphToMps(7)).damped_hz;
  const double f21 = SwayYawMode(1000, MphToMps(21)).damped_hz;
  EXPECT_NEAR(f21 / f7, 3.0, 3e-3);
}

}  // namespace
}  // namespace trackride::vehicle_response
