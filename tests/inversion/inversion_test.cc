// Instrument inversion against synthetic tracks with a known A / Omega^n read through each
// instrument's geometry by synth (its definition, not its transfer function), and the mask
// against the zeros the formulas predict.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <stdexcept>

#include "core/channel_io.h"
#include "core/error.h"
#include "core/fft.h"
#include "core/units.h"
#include "inversion/invert.h"
#include "inversion/response.h"
#include "spectral/psd.h"
#include "synth/synth.h"

namespace trackride::inversion {
namespace {

constexpr double kDx = 0.1;        // m
constexpr std::size_t kN = 9000;   // samples: L = 900 m, 17 default (100 m, hann, 50 %) segments
constexpr double kB = 1.25;        // half-base b [m] (2b = 2.5 m)
constexpr double kGauge = 0.762;   // 2a [m], 2 ft 6 in
constexpr double kSpeed = 6.7;     // m/s (15 mph)

struct Case {
  Instrument instrument;
  Quantity quantity;
  double a, n;
};

// The channel of a Gaussian track (random amplitudes) read through `c.instrument` on the grid.
Channel SyntheticChannel(const Case& c, std::uint64_t seed, double omega_min_cpm = 0.05,
                         double omega_max_cpm = 4.5) {
  synth::IrregularityOptions io;
  io.law = {c.a, c.n};
  io.period_m = kN * kDx;
  io.omega_min_cpm = omega_min_cpm;
  io.omega_max_cpm = omega_max_cpm;
  io.seed = seed;
  io.random_amplitudes = true;
  const auto track = std::make_unique<synth::Irregularity>(io);
  synth::InstrumentGeometry g;
  g.instrument = c.instrument;
  g.half_base_m = kB;
  g.gauge_m = kGauge;
  g.speed_mps = kSpeed;
  Channel ch;
  ch.name = std::string(InstrumentName(c.instrument));
  ch.quantity = c.quantity;
  ch.instrument = c.instrument;
  ch.format = ChannelFormat::kLogged;
  ch.source_axis = SourceAxis::kDistance;
  ch.spacing_m = kDx;
  if (NeedsHalfBase(c.instrument)) ch.half_base_m = kB;
  if (c.instrument == Instrument::kAxleAccelerometer) ch.speed_mps = kSpeed;
  ch.segments.push_back({0.0, track->MeasureOnGrid(g, kDx, kN)});
  return ch;
}

SurveyInfo Survey() { return {"Test", "road", "2026-01-01", kGauge, ""}; }

// Fraction of the unmasked bins in [lo, hi] cycles/m whose true density A / Omega^n lies in
// the inverted spectrum's 95 % limits.
double Coverage(const Spectrum& t, const Case& c, std::size_t* used, double lo = 0.1, double hi = 4.0) {
  std::size_t in = 0, all = 0;
  for (std::size_t k = 0; k < t.frequency.size(); ++k) {
    const double om = t.frequency[k];
    if (t.masked[k] || om < lo || om > hi) continue;
    const double truth = c.a / std::pow(om, c.n);
    in += (t.lower[k] <= truth && truth <= t.upper[k]) ? 1 : 0;
    ++all;
  }
  *used = all;
  return all ? static_cast<double>(in) / all : 0.0;
}

TEST(Inversion, EachInstrumentInvertsToTheTrackWithinItsLimits) {
  // Truth inside the chi-square 95 % limits (nu ~ 32 from 17 hann segments) on >= 90 % of
  // the unmasked bins (the acceptance criterion; 95 % expected, the rest is the hann smoothing
  // bias beside the masked bands). Defaults throughout: psd 100 m hann 50 % linear detrend,
  // water level 0.1, guard 1 bin. Reference A: the thesis's mine values
  // (§3.3.4-3.3.5, docs/fit.md "References and comparisons").
  const Case cases[] = {
      {Instrument::kTilt, Quantity::kCrossLevel, 1e-7, 2},
      {Instrument::kGradient, Quantity::kVerticalProfile, 2e-8, 4},
      {Instrument::kMidChord, Quantity::kVerticalProfile, 5e-8, 4},
      {Instrument::kMidChord, Quantity::kLateralAlignment, 5e-6, 2},
      {Instrument::kAxleAccelerometer, Quantity::kVerticalProfile, 2e-8, 4},
      {Instrument::kDirect, Quantity::kCrossLevel, 1e-7, 2},
  };
  for (const Case& c : cases) {
    const Channel ch = SyntheticChannel(c, 17);
    const spectral::PsdResult psd = spectral::EstimatePsd(ch, {});
    const auto h = MakeResponse(ch, Survey(), std::nullopt);
    const InversionResult r = Invert(psd.spectrum, *h, {});
    std::size_t used = 0;
    const double cov = Coverage(r.track, c, &used);
    EXPECT_GE(cov, 0.90) << InstrumentName(c.instrument) << " " << QuantityName(c.quantity);
    std::printf("  %s / %s: truth within the 95 %% limits on %.3f of %zu unmasked bins\n",
                std::string(InstrumentName(c.instrument)).c_str(), std::string(QuantityName(c.quantity)).c_str(),
                cov, used);
    EXPECT_GT(used, 200u) << InstrumentName(c.instrument);
    EXPECT_EQ(r.track.domain, SpectrumDomain::kTrack);
    EXPECT_EQ(r.track.value_unit, "m");
  }
}

TEST(Inversion, ATimeRecordOfAxleAccelerationGivesBackTheProfile) {
  // The same acceleration logged by time at V: psd gives (m/s^2)^2/Hz at f = V Omega; invert
  // puts it back on Omega (eq 3.37) and applies eq 3.20, S_z(Omega) = V S_a(f) / (2 pi f)^4.
  const Case c{Instrument::kAxleAccelerometer, Quantity::kVerticalProfile, 2e-8, 4};
  Channel ch = SyntheticChannel(c, 23);
  ch.source_axis = SourceAxis::kTime;
  const spectral::PsdResult psd = spectral::EstimatePsd(ch, {});
  ASSERT_EQ(psd.spectrum.frequency_unit, FrequencyUnit::kHertz);
  const auto h = MakeResponse(ch, Survey(), std::nullopt);
  const InversionResult r = Invert(psd.spectrum, *h, {}, ch.speed_mps);
  std::size_t used = 0;
  const double cov = Coverage(r.track, c, &used);
  EXPECT_GE(cov, 0.90);
  std::printf("  axle_accelerometer by time (Hz): %.3f of %zu unmasked bins\n", cov, used);
  EXPECT_NEAR(r.track.bin_width, 0.01, 1e-12);
  // Eq 3.20 term by term at one bin: V S_a(f) / (2 pi f)^4.
  const std::size_t k = 150;
  const double f = psd.spectrum.frequency[k];
  EXPECT_NEAR(r.track.density[k] / (kSpeed * psd.spectrum.density[k] / std::pow(2 * kPi * f, 4)), 1.0, 1e-12);
  EXPECT_THROW(Invert(psd.spectrum, *h, {}, std::nullopt), InputError);
}

TEST(Inversion, AxleVehicleCorrectionRecoversTheProfileOverTheBandItAllows) {
  // The axle follows the track through H_vp (eq 3.21-3.22): apply it to the synthetic axle
  // acceleration by FFT (z_t / z_m written here from the equations of motion 3.21), then
  // invert with the correction. The thesis's model is undamped: it has a zero at the car-body
  // frequency f_b = sqrt(k/m_b)/2pi = 7.1 Hz and an infinite axle resonance at 5.97 Hz, whose
  // leaked line would swamp every bin nearby; the correction is for the band above the
  // body resonance (omega^2 >> omega_b^2, eq 3.24), so the track is synthesised over
  // 1.4..4.4 cycles/m = 9.4..29.5 Hz at 6.7 m/s. There the truth is within the limits on
  // >= 90 % of the unmasked bins with the correction; without it the estimate is off by
  // |H_vp|^2 (0.3 at 9.4 Hz, 5.6 at 29.5 Hz) and misses on most bins.
  const Case c{Instrument::kAxleAccelerometer, Quantity::kVerticalProfile, 2e-8, 4};
  Channel ch = SyntheticChannel(c, 29, 1.4, 4.4);
  const AxleModel m;  // 150 kg, 1000 kg, 2e6 N/m, 5e6 N/m
  {
    RealFft fft(kN);
    std::vector<std::complex<double>> spec(fft.bins());
    fft.Forward(ch.segments[0].values, spec);
    for (std::size_t k = 0; k < spec.size(); ++k) {
      const double w = 2 * kPi * kSpeed * k / (kN * kDx);  // rad/s at Omega = k / L
      // m z_m'' + (k + k_t) z_m - k z_b = k_t z_t and m_b z_b'' + k z_b = k z_m, s = j w:
      const double zb_per_zm = m.suspension_npm / (m.suspension_npm - m.half_body_mass_kg * w * w);
      const double zt_per_zm =
          (m.suspension_npm + m.track_npm - m.wheel_mass_kg * w * w - m.suspension_npm * zb_per_zm) / m.track_npm;
      spec[k] /= zt_per_zm;
    }
    std::vector<double> out(kN);
    fft.Inverse(spec, out);
    for (std::size_t j = 0; j < kN; ++j) ch.segments[0].values[j] = out[j] / kN;
  }
  const spectral::PsdResult psd = spectral::EstimatePsd(ch, {});
  const InversionResult with = Invert(psd.spectrum, *MakeResponse(ch, Survey(), m), {.axle_correction = m});
  std::size_t used = 0;
  const double cov = Coverage(with.track, c, &used, 1.45, 4.35);
  EXPECT_GE(cov, 0.90);
  EXPECT_GT(used, 250u);
  std::printf("  axle_accelerometer with correction: %.3f of %zu unmasked bins\n", cov, used);
  // The zero at Omega = f_b / V is in the mask, and the report says the correction was applied.
  const double zb = m.BodyFrequencyHz() / kSpeed;
  EXPECT_EQ(with.track.masked[std::llround(zb / with.track.bin_width)], 1);
  EXPECT_EQ(with.report["response_parameters"]["vehicle_correction"], true);
  const InversionResult without = Invert(psd.spectrum, *MakeResponse(ch, Survey(), std::nullopt), {});
  EXPECT_LT(Coverage(without.track, c, &used, 1.45, 4.35), 0.5);
  EXPECT_EQ(without.report["response_parameters"]["vehicle_correction"], false);
}

// The closed-form zeros of each instrument (thesis section 3.2, docs/spectral.md), written out here.
std::vector<double> ExpectedZeros(Instrument i, double hi) {
  std::vector<double> z;
  for (int k = 0;; ++k) {
    double om = 0;
    if (i == Instrument::kTilt) om = (2.0 * k + 1) / (4 * kB);
    if (i == Instrument::kGradient) om = k / (2 * kB);
    if (i == Instrument::kMidChord) om = k / kB;
    if (om > hi) break;
    z.push_back(om);
  }
  return z;
}

TEST(Inversion, MasksBinsExactlyAtTheInstrumentZeros) {
  // Water level 0 and no guard: the masked bins are bin 0 and exactly the bins nearest the
  // zeros (2k+1)/4b (tilt), k/2b (gradient), k/b (mid-chord); b = 1.25 m puts every zero on a
  // bin centre (multiples of 0.01 cycles/m). There |H|^2 is ~1e-32, which would otherwise be
  // divided; the estimate is never a number there.
  for (Instrument ins : {Instrument::kTilt, Instrument::kGradient, Instrument::kMidChord}) {
    const Quantity q = ins == Instrument::kTilt ? Quantity::kCrossLevel : Quantity::kVerticalProfile;
    const Channel ch = SyntheticChannel({ins, q, 1e-7, 2}, 5);
    const spectral::PsdResult psd = spectral::EstimatePsd(ch, {});
    const InversionResult r =
        Invert(psd.spectrum, *MakeResponse(ch, Survey(), std::nullopt), {.water_level = 0, .guard_bins = 0});
    const double d = r.track.bin_width;
    std::vector<std::uint8_t> expect(r.track.frequency.size(), 0);
    expect[0] = 1;
    for (double z : ExpectedZeros(ins, r.track.frequency.back())) expect[std::llround(z / d)] = 1;
    EXPECT_EQ(r.track.masked, expect) << InstrumentName(ins);
    for (std::size_t k = 0; k < expect.size(); ++k) {
      EXPECT_EQ(std::isnan(r.track.density[k]), expect[k] == 1) << InstrumentName(ins) << " bin " << k;
    }
  }
}

TEST(Inversion, DefaultMaskIsTheZerosWithGuardAndTheWaterLevel) {
  // The default rule, recomputed here from the closed forms: bin k masked iff k = 0, or
  // |k - round(z / dOmega)| <= 1 for a zero z, or the relative gain is < 0.1: sin^2(pi Omega b)
  // (mid-chord, |H|/2), |cos(2 pi Omega b)| (tilt), |sin(2 pi Omega b)| (gradient).
  for (Instrument ins : {Instrument::kTilt, Instrument::kGradient, Instrument::kMidChord}) {
    const Quantity q = ins == Instrument::kTilt ? Quantity::kCrossLevel : Quantity::kVerticalProfile;
    const Channel ch = SyntheticChannel({ins, q, 1e-7, 2}, 5);
    const spectral::PsdResult psd = spectral::EstimatePsd(ch, {});
    const InversionResult r = Invert(psd.spectrum, *MakeResponse(ch, Survey(), std::nullopt), {});
    const double d = r.track.bin_width;
    const std::size_t nb = r.track.frequency.size();
    std::vector<std::uint8_t> expect(nb, 0);
    expect[0] = 1;
    for (double z : ExpectedZeros(ins, r.track.frequency.back() + d)) {
      const long long kz = std::llround(z / d);
      for (long long k = kz - 1; k <= kz + 1; ++k) {
        if (k >= 0 && k < static_cast<long long>(nb)) expect[k] = 1;
      }
    }
    std::size_t floor_only = 0;
    for (std::size_t k = 0; k < nb; ++k) {
      const double om = k * d;
      double rel = 0;
      if (ins == Instrument::kTilt) rel = std::abs(std::cos(2 * kPi * om * kB));
      if (ins == Instrument::kGradient) rel = std::abs(std::sin(2 * kPi * om * kB));
      if (ins == Instrument::kMidChord) rel = std::pow(std::sin(kPi * om * kB), 2);
      if (rel < 0.1 && !expect[k]) {
        expect[k] = 1;
        ++floor_only;
      }
    }
    EXPECT_EQ(r.track.masked, expect) << InstrumentName(ins);
    // For mid-chord (a double zero) the floor widens the mask beyond the guard; for tilt and
    // gradient |cos| or |sin| < 0.1 spans +-1.3 bins, inside the guard.
    if (ins == Instrument::kMidChord) {
      EXPECT_GT(floor_only, 0u);
    }
    // The surviving dof travel with the result.
    double dof = 0;
    for (std::size_t k = 0; k < nb; ++k) dof += expect[k] ? 0 : psd.spectrum.dof[k];
    EXPECT_DOUBLE_EQ(r.dof_surviving, dof);
    EXPECT_EQ(r.bins_masked + r.bins_used, nb);
  }
}

TEST(Inversion, AChartsResamplingGainIsDividedOutAndMaskedBelowTheWaterLevel) {
  // A gain table falling linearly from 1 at 0 to 0.004 at 5 cycles/m: each unmasked bin comes
  // out as S / (|H|^2 G(Omega)); where what is divided is below the water level,
  // (|H| / nominal)^2 G = cos^2(2 pi Omega b) G < 0.01, the bin is masked (bit 8).
  const Case c{Instrument::kTilt, Quantity::kCrossLevel, 1e-7, 2};
  const Channel ch = SyntheticChannel(c, 5);
  const spectral::PsdResult psd = spectral::EstimatePsd(ch, {});
  const auto h = MakeResponse(ch, Survey(), std::nullopt);
  ResamplingResponse g;
  g.method = ResampleMethod::kLinear;
  g.compensate = true;
  for (int i = 0; i <= 100; ++i) {
    g.frequency_cpm.push_back(0.05 * i);
    g.power_gain.push_back(1 - 0.996 * i / 100.0);
  }
  const InversionResult plain = Invert(psd.spectrum, *h, {});
  const InversionResult comp = Invert(psd.spectrum, *h, {}, std::nullopt, g);
  ASSERT_EQ(comp.resampling_gain.size(), plain.track.frequency.size());
  std::size_t masked_by_gain = 0, checked = 0;
  for (std::size_t k = 0; k < plain.track.frequency.size(); ++k) {
    const double om = plain.track.frequency[k];
    const double gain = om <= 5 ? 1 - 0.996 * om / 5 : 1.0;
    EXPECT_NEAR(comp.resampling_gain[k], gain, 1e-12);
    if (plain.track.masked[k]) {
      EXPECT_TRUE(comp.track.masked[k]);
      continue;
    }
    const double rel = std::abs(std::cos(2 * kPi * om * kB));
    if (rel * rel * gain < 0.01) {
      EXPECT_TRUE(comp.track.masked[k]) << om;
      EXPECT_TRUE(comp.reason[k] & kResamplingBelowWaterLevel);
      ++masked_by_gain;
      continue;
    }
    ASSERT_FALSE(comp.track.masked[k]) << om;
    EXPECT_NEAR(comp.track.density[k], plain.track.density[k] / gain, 1e-12 * comp.track.density[k]);
    ++checked;
  }
  EXPECT_GT(masked_by_gain, 0u);
  EXPECT_GT(checked, 100u);
  EXPECT_TRUE(comp.report["resampling"]["compensated"].get<bool>());
  // Not compensated where ingest said so, or where the option turns it off.
  g.compensate = false;
  EXPECT_TRUE(Invert(psd.spectrum, *h, {}, std::nullopt, g).resampling_gain.empty());
  g.compensate = true;
  InversionOptions off;
  off.compensate_resampling = false;
  const InversionResult r = Invert(psd.spectrum, *h, off, std::nullopt, g);
  EXPECT_TRUE(r.resampling_gain.empty());
  EXPECT_FALSE(r.report["resampling"]["compensated"].get<bool>());
}

TEST(ResamplingResponse, TheTopBinAnUlpAboveNyquistGetsTheLastGainAndFurtherOutIsAnError) {
  // psd's top bin (n/2) / (n dx) can exceed 0.5 / dx by an ulp (dx = 0.36 m, n = 102).
  ResamplingResponse g;
  g.method = ResampleMethod::kLinear;
  g.compensate = true;
  const double dx = 0.36, nyquist = 0.5 / dx;
  for (int i = 0; i <= 256; ++i) {
    g.frequency_cpm.push_back(nyquist * i / 256);
    g.power_gain.push_back(1 - 0.4 * i / 256.0);
  }
  const double top = 51.0 / (102 * dx);
  EXPECT_NEAR(g.PowerGainAt(top), 0.6, 1e-12);
  EXPECT_NEAR(g.PowerGainAt(0.5 * nyquist), 0.8, 1e-12);
  EXPECT_THROW(g.PowerGainAt(1.01 * nyquist), std::out_of_range);
}

TEST(ResamplingResponse, AMalformedTableIsAnInputErrorNamingTheField) {
  const double dx = 0.36, nyquist = 0.5 / dx;
  Json ok{{"method", "linear"}, {"median_point_spacing_m", 0.18}, {"compensate", true}};
  std::vector<double> f, gain;
  for (int i = 0; i <= 8; ++i) {
    f.push_back(nyquist * i / 8);
    gain.push_back(1 - 0.04 * i);
  }
  ok["frequency_cpm"] = f;
  ok["power_gain"] = gain;
  EXPECT_NO_THROW(ResamplingFromJson(ok, "x.json", "channel.resampling.", dx));
  auto field_of = [&](Json j) {
    try {
      ResamplingFromJson(j, "x.json", "channel.resampling.", dx);
    } catch (const InputError& e) {
      return e.where().field;
    }
    return std::string("no error");
  };
  Json bad = ok;
  bad["note"] = 3;
  EXPECT_EQ(field_of(bad), "channel.resampling.note");
  bad = ok;
  bad["frequency_cpm"][3] = 0.5;
  EXPECT_EQ(field_of(bad), "channel.resampling.frequency_cpm");
  EXPECT_EQ(field_of(ok), "no error");
  bad = ok;
  bad["power_gain"][2] = 1.5;
  EXPECT_EQ(field_of(bad), "channel.resampling.power_gain");
  bad = ok;
  bad["median_point_spacing_m"] = 0;
  EXPECT_EQ(field_of(bad), "channel.resampling.median_point_spacing_m");
  EXPECT_EQ(field_of(ok), "no error");
  // The grid of another spacing.
  try {
    ResamplingFromJson(ok, "x.json", "channel.resampling.", 0.5);
    ADD_FAILURE() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().field, "channel.resampling.frequency_cpm");
  }
}

TEST(TiltResponse, MagnitudeIsAbsCosOverGaugeNotTheScannedRoot) {
  // Erratum 5: |H_c| = |cos(2 pi Omega b)| / (2a), not sqrt(cos^2(2 pi Omega b) / 2a). At
  // Omega = 0 with 2a = 0.762 m: |H|^2 = 1/0.762^2 = 1.722 rad^2/m^2 (the printed form gives
  // 1/0.762 = 1.312). The synthetic round trip above pins the level; here the value.
  const TiltCrossLevelResponse h(kB, kGauge);
  EXPECT_NEAR(h.MagnitudeSquared(0.0), 1.0 / (kGauge * kGauge), 1e-15);
  EXPECT_NEAR(h.MagnitudeSquared(0.1), std::pow(std::cos(2 * kPi * 0.1 * kB) / kGauge, 2), 1e-15);
  // The level of the inverted cross-level: the median ratio to the truth is ~1; with the
  // printed form the ratio would be 2a = 0.762 (|H|^2 larger by 1/2a).
  const Case c{Instrument::kTilt, Quantity::kCrossLevel, 1e-7, 2};
  const Channel ch = SyntheticChannel(c, 31);
  const InversionResult r =
      Invert(spectral::EstimatePsd(ch, {}).spectrum, *MakeResponse(ch, Survey(), std::nullopt), {});
  double log_sum = 0;
  std::size_t used = 0;
  for (std::size_t k = 0; k < r.track.frequency.size(); ++k) {
    const double om = r.track.frequency[k];
    if (r.track.masked[k] || om < 0.1 || om > 4) continue;
    log_sum += std::log(r.track.density[k] / (c.a / (om * om)));
    ++used;
  }
  // Mean log ratio of ~300 bins with nu ~ 32: E = psi(nu/2) - ln(nu/2) ~ -0.03, sd of the
  // mean ~ sqrt(2/32)/sqrt(300 / 3) = 0.025 (adjacent hann bins correlated: /3). ln 0.762 = -0.27.
  EXPECT_NEAR(log_sum / used, -0.03, 0.1);
}

TEST(Inversion, BadInstrumentSetupsAreInputErrorsNamingTheField) {
  auto field_of = [](const Channel& ch, const SurveyInfo& s) -> std::string {
    try {
      MakeResponse(ch, s, std::nullopt);
    } catch (const InputError& e) {
      return e.where().field;
    }
    return "";
  };
  Channel ch;
  ch.name = "x";
  ch.instrument = Instrument::kTilt;
  ch.quantity = Quantity::kVerticalProfile;  // tilt measures cross-level only
  ch.half_base_m = 1.25;
  EXPECT_EQ(field_of(ch, Survey()), "channel.instrument");
  ch.quantity = Quantity::kCrossLevel;
  ch.half_base_m = 0.0;
  EXPECT_EQ(field_of(ch, Survey()), "channel.half_base_m");
  ch.half_base_m = -1.0;
  EXPECT_EQ(field_of(ch, Survey()), "channel.half_base_m");
  ch.half_base_m.reset();
  EXPECT_EQ(field_of(ch, Survey()), "channel.half_base_m");
  ch.half_base_m = 1.25;
  SurveyInfo s = Survey();
  s.gauge_m = 0;
  EXPECT_EQ(field_of(ch, s), "survey.gauge_m");
  ch.instrument = Instrument::kAxleAccelerometer;
  ch.quantity = Quantity::kVerticalProfile;
  ch.speed_mps = 0.0;
  EXPECT_EQ(field_of(ch, Survey()), "channel.speed_mps");
  ch.speed_mps = -3.0;
  EXPECT_EQ(field_of(ch, Survey()), "channel.speed_mps");
  InversionOptions o;
  o.water_level = 1.0;
  EXPECT_THROW(o.Validate(), InputError);
}

}  // namespace
}  // namespace trackride::inversion
