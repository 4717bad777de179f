// Transfer functions, spectra, band rms, modes and step response against closed forms and the
// thesis's tables.
#include <cmath>
#include <tuple>

#include <gtest/gtest.h>

#include "core/units.h"
#include "test_util.h"
#include "vehicle_response/catalogue.h"
#include "vehicle_response/report.h"
#include "vehicle_response/response.h"

namespace trackride::vehicle_response {
namespace {


const Mode& ModeDominatedBy(const ModesResult& r, const std::string& dof) {
  const Mode* best = nullptr;
  for (const Mode& m : r.modes) {
    if (m.dominant_dof == dof && (best == nullptr || m.dominant_share > best->dominant_share)) best = &m;
  }
  EXPECT_NE(best, nullptr) << dof;
  return *best;
}

TEST(FrequencyResponse, OneDofOscillatorMatchesClosedForm) {
  const double m = 500, k = 2e5, c = 2000;
  const LinearSystem s = Assemble(ParseVehicleToml(testing::OneDofToml(m, k, c), "one.toml"));
  std::vector<double> f;
  for (double x = 0.1; x < 20; x += 0.37) f.push_back(x);
  const ResponseCache cache(s, f);
  const Eigen::MatrixXcd h = cache.Outputs(5.0);
  for (std::size_t i = 0; i < f.size(); ++i) {
    const double w = kTwoPi * f[i];
    const Complex expect = Complex(k, w * c) / Complex(k - m * w * w, w * c);
    EXPECT_NEAR(std::abs(h(0, static_cast<long>(i))), std::abs(expect), 1e-12 * std::abs(expect));
    EXPECT_NEAR(std::arg(h(0, static_cast<long>(i))), std::arg(expect), 1e-12);
  }
}

TEST(FrequencyResponse, OneDofOscillatorPeaksAtItsDampedResonance) {
  const double m = 500, k = 2e5, c = 200;  // light damping
  const LinearSystem s = Assemble(ParseVehicleToml(testing::OneDofToml(m, k, c), "one.toml"));
  const ModesResult r = ComputeModes(s);
  ASSERT_EQ(r.modes.size(), 1u);
  const double wn = std::sqrt(k / m), zeta = c / (2 * std::sqrt(k * m));
  EXPECT_NEAR(r.modes[0].undamped_hz, wn / kTwoPi, 1e-9);
  EXPECT_NEAR(r.modes[0].damping_ratio, zeta, 1e-9);
  EXPECT_NEAR(r.modes[0].damped_hz, wn * std::sqrt(1 - zeta * zeta) / kTwoPi, 1e-9);
}

TEST(FrequencyResponse, EveryVerticalOutputFollowsAUniformLiftExactly) {
  for (const auto& name : CatalogueNames()) {
    const Vehicle v = LoadVehicle(name);
    if (v.plane != Plane::kVertical) continue;
    SCOPED_TRACE(name);
    const LinearSystem s = Assemble(v);
    const ResponseCache cache(s, {1e-4});
    const Eigen::MatrixXcd h = cache.Outputs(5.0);
    for (std::size_t o = 0; o < s.outputs.size(); ++o) {
      if (s.outputs[o].unit != "m") continue;
      EXPECT_NEAR(std::abs(h(static_cast<long>(o), 0)), 1.0, 1e-5) << s.outputs[o].name;
    }
  }
}

TEST(FrequencyResponse, TwoAxleCarMatchesClosedFormOfEq228) {
  const LinearSystem s = Assemble(LoadVehicle("two_axle_car"));
  const double m = 1134, i = 1100, k = 2e6, c = 1.5e4, b = 0.69, x = 1.675;
  for (double mph : {5.0, 15.0, 25.0}) {
    const double v = MphToMps(mph);
    FrequencyGridOptions g;
    const auto f = g.Frequencies();
    const Eigen::MatrixXcd h = ResponseCache(s, f).Outputs(v);
    for (std::size_t n = 0; n < f.size(); ++n) {
      const double w = kTwoPi * f[n];
      const Complex jw(0, w), t2 = std::exp(-jw * (2 * b / v));
      // eq 2.28 with erratum 1: theta = b (c s + k)(u1 - u2) / (I s^2 + 2 b^2 c s + 2 b^2 k).
      const Complex z = (c * jw + k) * (1.0 + t2) / (-m * w * w + 2.0 * c * jw + 2.0 * k);
      const Complex th = b * (c * jw + k) * (1.0 - t2) / (-i * w * w + 2 * b * b * c * jw + 2 * b * b * k);
      EXPECT_NEAR(std::abs(h(0, static_cast<long>(n)) - (z + x * th)), 0, 1e-12 * std::abs(z + x * th));
      EXPECT_NEAR(std::abs(h(3, static_cast<long>(n)) - th), 0, 1e-12 * std::abs(th) + 1e-15);
    }
  }
}

TEST(FrequencyResponse, FactoredReuseEqualsTheDirectSolve) {
  const LinearSystem s = Assemble(LoadVehicle("gondola_car"));
  const std::vector<double> f{0.3, 1.3, 4.0, 8.3, 12.0, 19.9};
  const ResponseCache cache(s, f);
  for (double v : {2.0, 7.5, 13.0}) {
    const Eigen::MatrixXcd h = cache.Dofs(v);
    for (std::size_t k = 0; k < f.size(); ++k) {
      const Eigen::VectorXcd d = SolveDirect(s, f[k], v);
      EXPECT_LT((h.col(static_cast<long>(k)) - d).norm(), 1e-12 * d.norm());
    }
  }
}

TEST(BandRms, SuspensionlessVehicleMatchesEq42) {
  const Vehicle v = LoadVehicle("suspensionless_vehicle");
  const LinearSystem s = Assemble(v);
  RespondOptions o;
  o.speed_mps = MphToMps(15);
  const double a = 5e-8;
  const RespondResult r = Respond(v, s, InputSpectrum::PowerLaw("vertical_profile", a, 4), o);
  ASSERT_EQ(r.rms.bands.size(), 14u);  // 1 ... 20 Hz
  EXPECT_DOUBLE_EQ(r.rms.bands.front().nominal_hz, 1.0);
  EXPECT_DOUBLE_EQ(r.rms.bands.back().nominal_hz, 20.0);
  for (std::size_t b = 0; b < r.rms.bands.size(); ++b) {
    const double df = r.rms.bands[b].upper_hz - r.rms.bands[b].lower_hz;
    const double expect = std::sqrt(std::pow(kTwoPi, 4) * a * std::pow(o.speed_mps, 3) * df);  // eq 4.2
    EXPECT_NEAR(r.rms.outputs[0].rms[b], expect, 1e-6 * expect);
  }
}

TEST(BandRms, BandsTogetherGiveTheIntegralOverAllEdges) {
  // Parseval-style consistency: the total is the root-sum-square of the bands, and for the 1-DOF
  // oscillator on a white acceleration input it equals the closed-form integral.
  const double m = 500, k = 2e5, c = 4000;
  const Vehicle v = ParseVehicleToml(testing::OneDofToml(m, k, c), "one.toml");
  const LinearSystem s = Assemble(v);
  RespondOptions o;
  o.speed_mps = 10;
  o.bands.points_per_band = 512;
  // S_u(f) = A V^3 / f^4 makes omega^4 S_u constant: S_qdd = (2 pi)^4 A V^3 |H|^2.
  const double a = 1e-8;
  const RespondResult r = Respond(v, s, InputSpectrum::PowerLaw("vertical_profile", a, 4), o);
  double sum = 0;
  for (double x : r.rms.outputs[0].rms) sum += x * x;
  EXPECT_NEAR(r.rms.outputs[0].total_rms, std::sqrt(sum), 1e-12);
  // Reference: the same integral by an independent fine trapezoid over the band edges.
  const double lo = r.rms.bands.front().lower_hz, hi = r.rms.bands.back().upper_hz;
  double ref = 0;
  const int n = 200000;
  for (int i = 0; i <= n; ++i) {
    const double f = lo + (hi - lo) * i / n, w = kTwoPi * f;
    const double h2 = std::norm(Complex(k, w * c) / Complex(k - m * w * w, w * c));
    ref += (i == 0 || i == n ? 0.5 : 1.0) * std::pow(kTwoPi, 4) * a * std::pow(o.speed_mps, 3) * h2;
  }
  ref *= (hi - lo) / n;
  EXPECT_NEAR(r.rms.outputs[0].total_rms, std::sqrt(ref), 1e-6 * std::sqrt(ref));
}

TEST(BandRms, TabulatedSpectrumOutsideItsRangeIsNotCovered) {
  Spectrum sp;
  sp.domain = SpectrumDomain::kTrack;
  sp.quantity = Quantity::kVerticalProfile;
  for (double om = 0.1; om <= 1.0; om += 0.1) {
    sp.frequency.push_back(om);
    sp.density.push_back(5e-8 / std::pow(om, 4));
  }
  const Vehicle v = LoadVehicle("two_axle_car");
  RespondOptions o;
  o.speed_mps = 5;  // bands 1-20 Hz need Omega 0.18-4.5 cyc/m: the top is not covered
  const RespondResult r = Respond(v, Assemble(v), InputSpectrum::Table(sp, "t.psd.json"), o);
  EXPECT_TRUE(r.rms.outputs[0].covered[1]);
  EXPECT_FALSE(r.rms.outputs[0].covered.back());
  EXPECT_TRUE(std::isnan(r.rms.outputs[0].total_rms));
  // Where covered, it agrees with the power law it tabulates (log-log interpolation is exact).
  const RespondResult p = Respond(v, Assemble(v), InputSpectrum::PowerLaw("vertical_profile", 5e-8, 4), o);
  EXPECT_NEAR(r.rms.outputs[0].rms[2], p.rms.outputs[0].rms[2], 1e-9 * p.rms.outputs[0].rms[2]);
}

TEST(BandRms, RmsScalesWithTheSquareRootOfRoughness) {
  const Vehicle v = LoadVehicle("gondola_car");
  const LinearSystem s = Assemble(v);
  RespondOptions o;
  o.speed_mps = 10;
  const auto r1 = Respond(v, s, InputSpectrum::PowerLaw("vertical_profile", 2e-8, 4), o);
  const auto r4 = Respond(v, s, InputSpectrum::PowerLaw("vertical_profile", 8e-8, 4), o);
  EXPECT_NEAR(r4.rms.outputs[2].rms[5], 2 * r1.rms.outputs[2].rms[5], 1e-12);
}

TEST(Modes, TwoAxleCarPitchIsTable81Within3Percent) {
  const ModesResult r = ComputeModes(Assemble(LoadVehicle("two_axle_car")));
  const Mode& pitch = ModeDominatedBy(r, "car_body.pitch");
  EXPECT_NEAR(pitch.damped_hz, 6.6, 0.03 * 6.6);
  // Undamped: sqrt(2 b^2 k / I) / 2 pi (eq 2.28).
  EXPECT_NEAR(pitch.undamped_hz, std::sqrt(2 * 0.69 * 0.69 * 2e6 / 1100) / kTwoPi, 1e-9);
  const Mode& bounce = ModeDominatedBy(r, "car_body.bounce");
  EXPECT_NEAR(bounce.undamped_hz, std::sqrt(2 * 2e6 / 1134) / kTwoPi, 1e-9);  // 9.5 Hz (erratum 2)
  EXPECT_LT(r.max_residual, 1e-10);
}

TEST(Modes, TwoAxleLocomotivePitchIsTable82Within3Percent) {
  const ModesResult r = ComputeModes(Assemble(LoadVehicle("two_axle_locomotive")));
  EXPECT_NEAR(ModeDominatedBy(r, "locomotive.pitch").damped_hz, 1.8, 0.03 * 1.8);
  // Bounce with K per axle is sqrt(2K/m)/2pi = 3.44 Hz, not Table 8.2's 2.4 Hz (erratum 2).
  EXPECT_NEAR(ModeDominatedBy(r, "locomotive.bounce").undamped_hz, std::sqrt(2 * 3.5e6 / 15000) / kTwoPi, 1e-9);
}

TEST(Modes, GondolaCarBodyPitchIsOverdampedAsTable61Shows) {
  const ModesResult r = ComputeModes(Assemble(LoadVehicle("gondola_car")));
  bool found = false;
  for (const Mode& m : r.modes) {
    if (m.dominant_dof == "car_body.pitch") {
      found = true;
      EXPECT_FALSE(m.oscillatory);
      EXPECT_GE(m.damping_ratio, 1.0);
    }
  }
  EXPECT_TRUE(found);
  EXPECT_NEAR(ModeDominatedBy(r, "locomotive.bounce").damped_hz, 4.0, 0.05 * 4.0);
}

TEST(StepResponse, TwoAxleCarSettlesToTheStaticAnswer) {
  const LinearSystem s = Assemble(LoadVehicle("two_axle_car"));
  StepOptions o;
  o.height_m = 0.006;  // a 12 mm step in one rail is a 6 mm step of the vertical profile
  o.speed_mps = MphToMps(13);
  o.duration_s = 4;
  const StepResponse r = ComputeStepResponse(s, o);
  EXPECT_NEAR(r.q_static(0), 0.006, 1e-12);
  EXPECT_NEAR(r.q_static(1), 0.0, 1e-12);
  EXPECT_NEAR(r.q_final(0), 0.006, 1e-7);
  EXPECT_NEAR(r.q_final(1), 0.0, 1e-7);
}

TEST(StepResponse, HalvingTheStepChangesTheAnswerAtFourthOrder) {
  const LinearSystem s = Assemble(LoadVehicle("two_axle_car"));
  StepOptions o;
  o.speed_mps = MphToMps(13);
  o.duration_s = 0.5;
  auto at_end = [&](double dt) {
    o.dt_s = dt;
    return ComputeStepResponse(s, o).outputs(0, Eigen::last);
  };
  const double a = at_end(4e-3), b = at_end(2e-3), c = at_end(1e-3);
  const double ratio = (a - b) / (b - c);
  EXPECT_NEAR(ratio, 16.0, 3.0);  // RK4: error ~ dt^4
  EXPECT_LT(std::abs(b - c), 1e-8);
}

TEST(StepResponse, VelocityEnergyEqualsTheFrequencyDomainIntegral) {
  // Parseval: for u = h step, the output velocity has transform h H(omega), so
  // integral z'(t)^2 dt = (h^2/pi) integral_0^inf |H(omega)|^2 d omega.
  const LinearSystem s = Assemble(LoadVehicle("two_axle_car"));
  StepOptions o;
  o.height_m = 0.006;
  o.speed_mps = MphToMps(13);
  o.duration_s = 6;
  o.dt_s = 5e-5;
  const StepResponse r = ComputeStepResponse(s, o);
  double time_energy = 0;
  for (std::size_t k = 1; k < r.t_s.size(); ++k) {
    const double dt = r.t_s[k] - r.t_s[k - 1];
    time_energy += 0.5 * dt * (std::pow(r.output_velocity(1, static_cast<long>(k)), 2) +
                               std::pow(r.output_velocity(1, static_cast<long>(k - 1)), 2));
  }
  // Trapezoid in f: fine below 50 Hz (resonances, delay ripple every V/2b = 4.2 Hz), coarser above.
  const double f0 = 1e-4, f1 = 50, f2 = 4000;
  double freq_energy = f0;  // [0, f0]: |H| = 1
  for (const auto& [lo, hi, step] : {std::tuple{f0, f1, 1e-3}, std::tuple{f1, f2, 2e-2}}) {
    FrequencyGridOptions g;
    g.f_min_hz = lo;
    g.f_max_hz = hi;
    g.step_hz = step;
    const auto f = g.Frequencies();
    const Eigen::MatrixXcd h = ResponseCache(s, f).Outputs(o.speed_mps);
    for (std::size_t k = 1; k < f.size(); ++k) {
      freq_energy += 0.5 * (std::norm(h(1, static_cast<long>(k))) + std::norm(h(1, static_cast<long>(k - 1)))) *
                     (f[k] - f[k - 1]);
    }
  }
  // Tail above f2: |H|^2 -> (c/(m omega))^2 |1 + T_2|^2, which averages 2 (c/(m omega))^2.
  const double w = kTwoPi * f2, cm = 1.5e4 / 1134;
  freq_energy += 2 * cm * cm / w / kTwoPi;
  freq_energy *= kTwoPi * o.height_m * o.height_m / kPi;  // d omega = 2 pi df
  EXPECT_NEAR(time_energy, freq_energy, 2e-3 * freq_energy);
}

}  // namespace
}  // namespace trackride::vehicle_response

namespace trackride::vehicle_response {
namespace {

TEST(FrequencyResponse, SuspensionlessLocomotiveDriverIsBouncePlusPitchOfErratum6) {
  // z = (u1 + u2)/2 + (b_o/2b)(u1 - u2), u2 = exp(-j omega 2b/V) u1; the pitch part alone has
  // magnitude (b_o/b) |sin(omega b/V)| (erratum 6), not (b_o/b)(1 - cos(2 b omega/V)).
  const LinearSystem s = Assemble(LoadVehicle("suspensionless_locomotive"));
  const double b = 0.6, bo = 2.26, v = MphToMps(15);
  FrequencyGridOptions g;
  const auto f = g.Frequencies();
  const Eigen::MatrixXcd h = ResponseCache(s, f).Outputs(v);
  for (std::size_t k = 0; k < f.size(); ++k) {
    const double w = 2 * kPi * f[k];
    const Complex t = std::polar(1.0, -w * 2 * b / v);
    const Complex expect = 0.5 * (1.0 + t) + bo / (2 * b) * (1.0 - t);
    EXPECT_NEAR(std::abs(h(0, static_cast<long>(k)) - expect), 0, 1e-6 * std::abs(expect));
    EXPECT_NEAR(std::abs(bo / (2 * b) * (1.0 - t)), bo / b * std::abs(std::sin(w * b / v)), 1e-12);
  }
}

}  // namespace
}  // namespace trackride::vehicle_response
