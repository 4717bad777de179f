// Chapter 5: the lateral wheelset, flange contact by the describing function, critical speed.
#include <cmath>

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/units.h"
#include "vehicle_response/catalogue.h"
#include "vehicle_response/report.h"
#include "vehicle_response/response.h"

namespace trackride::vehicle_response {
namespace {

constexpr double kKgt = 32500, kKgf = 6.5e6, kDelta = 0.0045;

TEST(DescribingFunction, IsTheTreadStiffnessWithoutFlangeContact) {
  EXPECT_EQ(DescribingFunction(0.001, kKgt, kKgf, kDelta), kKgt);
  EXPECT_EQ(DescribingFunction(kDelta, kKgt, kKgf, kDelta), kKgt);
}

TEST(DescribingFunction, IsContinuousAtContactAndTendsToTheFlangeStiffness) {
  EXPECT_NEAR(DescribingFunction(kDelta * (1 + 1e-12), kKgt, kKgf, kDelta), kKgt, 1e-3 * kKgt);
  EXPECT_NEAR(DescribingFunction(1e3 * kDelta, kKgt, kKgf, kDelta), kKgf, 2e-3 * kKgf);
  double prev = kKgt;
  for (double b = kDelta; b < 100 * kDelta; b *= 1.1) {
    const double n = DescribingFunction(b, kKgt, kKgf, kDelta);
    EXPECT_GE(n, prev);
    prev = n;
  }
}

TEST(DescribingFunction, MatchesTheFundamentalOfTheClippedForce) {
  // F1 = (2/pi) integral_0^pi F_g(B sin t) sin t dt for the bilinear spring of Fig 5.2(b).
  const double b = 3 * kDelta;
  const int n = 200000;
  double f1 = 0;
  for (int i = 0; i < n; ++i) {
    const double t = kPi * (i + 0.5) / n, x = b * std::sin(t);
    const double force = std::abs(x) <= kDelta ? kKgt * x : kKgt * kDelta + kKgf * (x - kDelta);
    f1 += force * std::sin(t);
  }
  f1 *= 2.0 / n;
  EXPECT_NEAR(DescribingFunction(b, kKgt, kKgf, kDelta), f1 / b, 1e-6 * f1 / b);
}

struct Fig55 {
  FlangeResponse df;
  Eigen::MatrixXcd linear;
  std::vector<double> f{0.5, 1, 2, 3, 5, 6, 8, 12, 20};
};

Fig55 SolveFig55() {
  const LinearSystem s = Assemble(LoadVehicle("pair_of_wheels"));
  const double v = MphToMps(17.5);
  Fig55 r;
  r.df = SolveFlangeContact(s, r.f, v, InputSpectrum::PowerLaw("lateral_alignment", 5e-6, 2));
  r.linear = ResponseCache(s, r.f, v).Outputs(v);
  return r;
}

TEST(FlangeContact, DiffersFromTheLinearResponseBelowFourHzAndAgreesAbove) {
  const Fig55 r = SolveFig55();
  for (std::size_t k = 0; k < r.f.size(); ++k) {
    const double lin = std::abs(r.linear(0, static_cast<long>(k)));
    const double df = std::abs(r.df.outputs(0, static_cast<long>(k)));
    SCOPED_TRACE(r.f[k]);
    if (r.f[k] <= 2) {
      EXPECT_TRUE(r.df.points[k].contact);
      EXPECT_GT(std::abs(df - lin) / lin, 0.1);
    }
    if (r.f[k] >= 5) {
      EXPECT_FALSE(r.df.points[k].contact);
      EXPECT_NEAR(df, lin, 1e-9 * lin);
    }
  }
}

// The speeds stage factors each speed once (FactorFlangeContact) and solves every input on those
// factors: the same bits as the solve from scratch, whatever inputs came before.
TEST(FlangeContact, SolveOnKeptFactorsEqualsTheSolveFromScratchExactly) {
  for (const char* name : {"pair_of_wheels", "wheelset", "two_axle_car_wheels"}) {
    SCOPED_TRACE(name);
    const LinearSystem s = Assemble(LoadVehicle(name));
    std::vector<double> f;
    for (double x = 0.8; x < 25; x *= 1.07) f.push_back(x);
    for (double mph : {2.0, 7.25, 17.5, 33.0}) {
      SCOPED_TRACE(mph);
      const double v = MphToMps(mph);
      const FlangeFactors factors = FactorFlangeContact(s, f, v);
      EXPECT_EQ(factors.speed_mps, v);
      EXPECT_GT(factors.bytes(), f.size() * sizeof(Complex));
      // Amplitudes from tread only to deep flange contact, in an order no search uses.
      for (double a : {1e-4, 1e-8, 5e-6, 2e-7, 3e-5}) {
        SCOPED_TRACE(a);
        const InputSpectrum in = InputSpectrum::PowerLaw("lateral_alignment", a, 2);
        const FlangeResponse kept = SolveFlangeContact(s, factors, in);
        const FlangeResponse fresh = SolveFlangeContact(s, f, v, in);
        ASSERT_EQ(kept.outputs.rows(), fresh.outputs.rows());
        ASSERT_EQ(kept.outputs.cols(), fresh.outputs.cols());
        for (long k = 0; k < fresh.outputs.cols(); ++k) {
          for (long o = 0; o < fresh.outputs.rows(); ++o) EXPECT_EQ(kept.outputs(o, k), fresh.outputs(o, k));
          for (long d = 0; d < fresh.dofs.rows(); ++d) EXPECT_EQ(kept.dofs(d, k), fresh.dofs(d, k));
          const auto i = static_cast<std::size_t>(k);
          EXPECT_EQ(kept.points[i].amplitude_m, fresh.points[i].amplitude_m);
          EXPECT_EQ(kept.points[i].iterations, fresh.points[i].iterations);
          EXPECT_EQ(kept.points[i].contact, fresh.points[i].contact);
        }
        EXPECT_EQ(kept.max_residual_m, fresh.max_residual_m);
      }
    }
  }
}

TEST(FlangeContact, FactorsRefuseAModelWithoutOneFlange) {
  EXPECT_THROW(FactorFlangeContact(Assemble(LoadVehicle("two_axle_car")), {1.0, 2.0}, 5.0), InputError);
}

TEST(FlangeContact, SolvedAmplitudeSatisfiesEq527WithSmallResidual) {
  const Fig55 r = SolveFig55();
  EXPECT_LT(r.df.max_residual_m, 1e-12);
  for (std::size_t k = 0; k < r.f.size(); ++k) {
    const auto& p = r.df.points[k];
    const Complex rel = 1.0 - r.df.dofs(0, static_cast<long>(k));
    EXPECT_NEAR(p.amplitude_m, std::abs(rel) * p.input_amplitude_m, 1e-9 * p.input_amplitude_m);
    EXPECT_NEAR(p.input_amplitude_m, std::sqrt(2 * 5e-6 * MphToMps(17.5) / r.f[k]), 1e-15);  // eq 5.24
  }
}

// Eq 5.27 checked from the solved DOFs, not from the solver's own residual: B = |T_i - g.q| B_a
// at every node, from tread only to deep flange contact; a node without contact (B within the
// clearance) is solved in closed form, with no iteration, and N(B) is the tread's stiffness there.
TEST(FlangeContact, EveryNodeSatisfiesEq527FromItsDofsAndOnlyContactIterates) {
  for (const char* name : {"pair_of_wheels", "wheelset", "two_axle_car_wheels"}) {
    SCOPED_TRACE(name);
    const LinearSystem s = Assemble(LoadVehicle(name));
    const FlangeContact& fc = s.flanges.at(0);
    std::vector<double> f;
    for (double x = 0.8; x < 25; x *= 1.07) f.push_back(x);
    int contact = 0, free = 0;
    for (double mph : {2.0, 12.0, 33.0}) {
      const FlangeFactors factors = FactorFlangeContact(s, f, MphToMps(mph));
      for (double a : {1e-8, 2e-7, 5e-6, 1e-4}) {
        SCOPED_TRACE(::testing::Message() << mph << " mph, A = " << a);
        const FlangeResponse r = SolveFlangeContact(s, factors, InputSpectrum::PowerLaw("lateral_alignment", a, 2));
        for (std::size_t k = 0; k < f.size(); ++k) {
          const auto col = static_cast<long>(k);
          const FlangePoint& p = r.points[k];
          const Complex rel = factors.t(fc.input, col) - fc.g.cast<Complex>().dot(r.dofs.col(col));
          EXPECT_NEAR(p.amplitude_m, std::abs(rel) * p.input_amplitude_m, 1e-10 * p.input_amplitude_m) << f[k] << " Hz";
          EXPECT_EQ(p.contact, p.amplitude_m > fc.clearance_m);
          if (p.contact) {
            ++contact;
            EXPECT_GT(p.iterations, 0);
          } else {
            ++free;
            EXPECT_EQ(p.iterations, 0);
            EXPECT_EQ(p.stiffness_n_per_m, fc.kg_tread);
          }
        }
      }
    }
    EXPECT_GT(contact, 0);
    EXPECT_GT(free, 0);
  }
}

TEST(FlangeContact, WheelRailForceIsSqrt2MassTimesRms) {
  const Vehicle v = LoadVehicle("pair_of_wheels");
  RespondOptions o;
  o.speed_mps = MphToMps(17.5);
  const RespondResult r = Respond(v, Assemble(v), InputSpectrum::PowerLaw("lateral_alignment", 5e-6, 2), o);
  ASSERT_TRUE(r.rms.outputs[0].force_n.has_value());
  EXPECT_NEAR(*r.rms.outputs[0].force_n, std::sqrt(2.0) * 150 * r.rms.outputs[0].total_rms, 1e-9);
  EXPECT_NEAR(*r.rms.outputs[0].force_ratio, *r.rms.outputs[0].force_n / 3250, 1e-12);
  EXPECT_TRUE(r.flange_contact_solved);
  EXPECT_GT(r.flange_nodes_in_contact, 0);
}

Vehicle Fig513Wheelset(double creep_factor, double stiffness_factor) {
  Vehicle w = LoadVehicle("wheelset");
  w.wheelsets[0].conicity = 0.5;
  w.wheelsets[0].kg_flange_n_per_m = 0;
  w.wheelsets[0].flange_clearance_m = 0;
  w.wheelsets[0].f11_n *= creep_factor;
  w.wheelsets[0].f22_n *= creep_factor;
  for (Element& e : w.elements) e.stiffness *= stiffness_factor;
  return w;
}

TEST(CriticalSpeed, ConventionalWheelsetAtConicityHalfIsAboveTheOperatingRange) {
  const double operating = MphToMps(25);  // gondola car, §6.1
  CriticalSpeedOptions o;
  o.v_max_mps = 300;
  const CriticalSpeedResult c = CriticalSpeed(Assemble(Fig513Wheelset(1, 1)), o);
  ASSERT_TRUE(c.found);
  EXPECT_GT(c.speed_mps, operating);
  EXPECT_GT(c.iterations, 0);
  EXPECT_LT(c.bracket_mps, 1e-5);
}

TEST(CriticalSpeed, TenTimesMoreFlexibleSuspensionFollowsTheClassicalLimit) {
  // The thesis says the critical speed stays above the operating range with a ten times more
  // flexible suspension; the physics of eq 5.38-5.39 gives the classical limit, which is not
  // (docs/validation.md reports it). This pins the model to the physics, not to the sentence.
  const double m = 150, izz = 35, ky = 2e5 + 32500, kpsi = 6e3, a = 0.38, r0 = 0.178, lam = 0.5;
  const double classical = std::sqrt((r0 * a / lam) * (ky + kpsi / (a * a)) / (m + izz / (a * a)));
  CriticalSpeedOptions o;
  o.v_max_mps = 300;
  const CriticalSpeedResult c = CriticalSpeed(Assemble(Fig513Wheelset(1, 0.1)), o);
  ASSERT_TRUE(c.found);
  EXPECT_NEAR(c.speed_mps, classical, 0.02 * classical);
}

TEST(CriticalSpeed, ApproachesTheClassicalLimitForLargeCreep) {
  const double m = 150, izz = 35, ky = 2e6 + 32500, kpsi = 6e4, a = 0.38, r0 = 0.178, lam = 0.5;
  // Erratum 13: V_c^2 = (r0 a/lambda0)(K_y + K_psi/a^2)/(m + I_zz/a^2); K_y includes K_gt.
  const double classical = std::sqrt((r0 * a / lam) * (ky + kpsi / (a * a)) / (m + izz / (a * a)));
  CriticalSpeedOptions o;
  o.v_max_mps = 300;
  const CriticalSpeedResult c = CriticalSpeed(Assemble(Fig513Wheelset(1e4, 1)), o);
  ASSERT_TRUE(c.found);
  EXPECT_NEAR(c.speed_mps, classical, 0.02 * classical);
  // The hunting frequency is the kinematic one, omega = V sqrt(lambda0/(r0 a)) (eq 5.47, erratum 7).
  EXPECT_NEAR(c.freq_hz, c.speed_mps * std::sqrt(lam / (r0 * a)) / (2 * kPi), 0.02 * c.freq_hz);
  // Eq 5.48 (I_zz = K_psi = 0) overestimates it.
  EXPECT_GT(std::sqrt((r0 * a / lam) * ky / m), 1.2 * c.speed_mps);
}

TEST(CriticalSpeed, ModelsWithoutCreepAreRejectedByTheCommandLayerNotHere) {
  // A creep model's modes depend on speed: asking without one is a programming error.
  EXPECT_THROW(ComputeModes(Assemble(LoadVehicle("wheelset"))), std::logic_error);
}

}  // namespace
}  // namespace trackride::vehicle_response
