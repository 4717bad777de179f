// The fit's verdict on itself (docs/fit.md, "Verdict", "Default band"): how often it doubts or
// rejects records that follow the law (the false-alarm rate), and that it does reject the ways
// of getting a wrong number it exists for. Records from tests/fit/synthetic.h.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "fit/fit.h"
#include "tests/fit/synthetic.h"

namespace trackride::fit {
namespace {

using namespace testing;  // the record generators of tests/fit/synthetic.h

// One configuration of seeded records that follow S = A / Omega^n.
struct Config {
  const char* name;
  double a, n;
  std::size_t samples;  // record length
  double dx_m;
  std::size_t segment;  // 0: raw periodogram of the whole record; else Hann segments of this many samples
  bool floor;           // fitted with the noise floor if significant (a rising shape h)
};

// h(Omega) = 1 + (Omega / 0.7)^2 stands for a chart's floor shape 1 / (|H|^2 G) (as in fit_test).
std::vector<double> FloorShape(const Spectrum& sp) {
  std::vector<double> h(sp.frequency.size());
  for (std::size_t k = 0; k < h.size(); ++k) h[k] = 1 + std::pow(sp.frequency[k] / 0.7, 2);
  return h;
}

struct Counts {
  int records = 0, doubtful = 0, rejected = 0, cut = 0, covered = 0;
  double sum_ratio = 0;
};

Counts RunConfig(const Config& c, int first_seed, int seeds) {
  Counts out;
  // A Welch record has no power below its segments' first bin: the test-side Welch does not
  // detrend, and longer waves would leak into the first bins (docs/fit.md, "Verdict").
  const double low = c.segment == 0 ? 0 : 1 / (c.segment * c.dx_m);
  const auto s = [&c, low](double om) { return om < low ? 0.0 : c.a / std::pow(om, c.n); };
  for (int seed = first_seed; seed < first_seed + seeds; ++seed) {
    const std::vector<double> x = GaussianRecord(s, c.samples, c.dx_m, static_cast<std::uint64_t>(seed));
    const Spectrum sp = c.segment == 0 ? Periodogram(x, c.dx_m, Quantity::kCrossLevel)
                                       : Welch(x, c.dx_m, c.segment, Quantity::kCrossLevel);
    FitOptions o;
    o.n = c.n;
    o.bin_variance_inflation = c.segment == 0 ? 1 : kHannBinVarianceInflation;
    o.window_neighbour_weight = c.segment == 0 ? 0 : 1.0 / 6;
    if (c.floor) o.noise_floor = NoiseFloorMode::kIfSignificant;
    const RoughnessFit f = FitRoughness(sp, o, c.floor ? FloorShape(sp) : std::vector<double>{});
    ++out.records;
    out.doubtful += f.quality != FitQuality::kGood;
    out.rejected += f.quality == FitQuality::kRejected;
    out.cut += f.content_edge && f.content_edge->applied;
    out.covered += f.a_ci95[0] <= c.a && c.a <= f.a_ci95[1];
    out.sum_ratio += f.a / c.a;
  }
  return out;
}

// The configurations: the thesis's chart sampling as a raw periodogram (N = 256, 0.36 m: 127
// independent bins of nu = 2 and the Nyquist bin of nu = 1) for n = 2 and 4, with the floor;
// a single Hann-tapered segment (as psd estimates a chart: nu = 2, adjacent bins correlated);
// Hann-Welch records of 50 and 200 segments (nu ~ 94 and 380, correlated bins).
const Config kConfigs[] = {
    {"periodogram n=2", 3e-8, 2, 256, 0.36, 0, false},
    {"periodogram n=4", 2e-8, 4, 256, 0.36, 0, false},
    {"periodogram n=2 floor auto", 3e-8, 2, 256, 0.36, 0, true},
    {"hann single segment n=2", 3e-8, 2, 256, 0.36, 256, false},
    {"welch 50 segments n=2", 3e-8, 2, 256 * 51 / 2 * 2, 0.36, 512, false},
    {"welch 200 segments n=4", 2e-8, 4, 128 * 201, 0.1, 256, false},
};

void Print(const Config& c, const Counts& k) {
  std::printf("%-28s %5d records: doubtful or worse %4d (%.2f %%), rejected %3d (%.2f %%), band cut %3d, "
              "covered %.3f, mean A/A_true %.4f\n",
              c.name, k.records, k.doubtful, 100.0 * k.doubtful / k.records, k.rejected, 100.0 * k.rejected / k.records,
              k.cut, static_cast<double>(k.covered) / k.records, k.sum_ratio / k.records);
}

// The study whose rates docs/fit.md records (about 20 s): 2000 records of each configuration.
TEST(VerdictStudy, DISABLED_FalseAlarmRatesOnRecordsThatFollowTheLaw) {
  for (const Config& c : kConfigs) Print(c, RunConfig(c, 1, 2000));
}

// The design rates (fit.h: kDoubtfulLevel, kRejectedLevel): under the law a fit is doubtful or
// worse with probability 1 % and rejected with 0.1 %. Over 1000 independent periodograms, 1000
// single Hann segments and 300 Welch records of 50 segments (2300 records, seeds apart from
// the study's): doubtful or worse ~ Binomial(2300, 0.01), 23 +- 4.8, so 8 .. 40 (-3.1 / +3.6 sd;
// the lower bound shows the verdict does respond at its level, P(<= 7) = 2e-4); rejected at most
// 1 % of the records (the required bound; 2.3 expected, P(> 23) < 1e-12 at the design rate, so it
// fails for a rate above about 0.6 %).
TEST(Verdict, FalseAlarmsOnRecordsThatFollowTheLawAreAtTheDesignRate) {
  Counts all;
  for (int i : {0, 3, 4}) {
    const Counts k = RunConfig(kConfigs[i], 100001, i == 4 ? 300 : 1000);
    Print(kConfigs[i], k);
    all.records += k.records;
    all.doubtful += k.doubtful;
    all.rejected += k.rejected;
  }
  EXPECT_GE(all.doubtful, 8);
  EXPECT_LE(all.doubtful, 40);
  EXPECT_LE(all.rejected, all.records / 100);
}

}  // namespace
}  // namespace trackride::fit

namespace trackride::fit {
namespace {

bool Says(const RoughnessFit& f, const std::string& what) {
  for (const std::string& r : f.quality_reasons) {
    if (r.find(what) != std::string::npos) return true;
  }
  return false;
}

constexpr std::size_t kN = 256;
constexpr double kDx = 0.36, kA = 3e-8;

// A raw periodogram of the thesis's chart size whose track has content only below `edge`.
Spectrum BandLimited(double edge, std::uint64_t seed) {
  const auto s = [edge](double om) { return om > edge ? 0.0 : kA / (om * om); };
  return Periodogram(GaussianRecord(s, kN, kDx, seed), kDx, Quantity::kCrossLevel);
}

TEST(Verdict, ABandBeyondTheContentIsRejectedNamingItAndWhereToLook) {
  // Content up to 60 % of the Nyquist frequency (1.389 cycles/m), fitted to 1.38 cycles/m: the
  // 51 bins above hold no power, A comes out about 0.6 of the truth.
  FitOptions o;
  o.band_cpm = std::array<double, 2>{0.01, 1.38};
  const RoughnessFit f = FitRoughness(BandLimited(0.6 * 1.389, 5), o);
  EXPECT_EQ(f.quality, FitQuality::kRejected);
  EXPECT_TRUE(Says(f, "the band runs beyond the data's content")) << f.quality_reasons.front();
  EXPECT_TRUE(Says(f, "the default band would stop at"));
  EXPECT_TRUE(Says(f, "residuals.csv"));
  EXPECT_LT(f.goodness.shape_score, 0);
  // The default band stops below the edge instead, and the fit is good.
  o.band_cpm.reset();
  const RoughnessFit g = FitRoughness(BandLimited(0.6 * 1.389, 5), o);
  EXPECT_EQ(g.quality, FitQuality::kGood);
  ASSERT_TRUE(g.content_edge && g.content_edge->applied);
  EXPECT_LE(g.band_cpm[1], 0.6 * 1.389);
}

TEST(Verdict, ANoiseFloorLeftInTheLawIsDoubtedNamingTheFloor) {
  // The rising floor of fit_test's NoiseFloor cases, 10 times as high (it then makes up most of
  // the top of the band), fitted without a floor: the spectrum rises above the law at the top.
  const auto h = [](double om) { return 1 + (om / 0.7) * (om / 0.7); };
  const auto s = [&h](double om) { return kA / (om * om) + 5e-8 * h(om); };
  FitOptions o;
  o.band_cpm = std::array<double, 2>{0.01, 1.38};
  const RoughnessFit f = FitRoughness(Periodogram(GaussianRecord(s, kN, kDx, 2), kDx, Quantity::kCrossLevel), o);
  EXPECT_NE(f.quality, FitQuality::kGood);
  EXPECT_GT(f.goodness.shape_score, 0);
  EXPECT_TRUE(Says(f, "a reading-noise floor (--noise-floor on)")) << f.quality_reasons.front();
}

TEST(Verdict, APeakTheLawDoesNotHaveIsRejectedAsStructure) {
  // One bin 1000 times the law (a rail-joint line, say): chi2_2 / 2 exceeds 1000 with
  // probability e^-1000, so the dispersion test rejects.
  Spectrum sp = Periodogram(GaussianRecord([](double om) { return kA / (om * om); }, kN, kDx, 4), kDx,
                            Quantity::kCrossLevel);
  sp.density[40] = 1000 * kA / std::pow(sp.frequency[40], 2);
  FitOptions o;
  o.band_cpm = std::array<double, 2>{0.01, 1.38};
  const RoughnessFit f = FitRoughness(sp, o);
  EXPECT_EQ(f.quality, FitQuality::kRejected);
  EXPECT_TRUE(Says(f, "peaks (rail joints"));
  EXPECT_DOUBLE_EQ(f.goodness.largest_departure_cpm, sp.frequency[40]);
}

TEST(Verdict, BinsSmootherThanTheirDofIsANoteNotADoubt) {
  // Exact amplitudes (no chi2 scatter at all): every r_k near 1, far less scatter than nu = 2
  // says. A is right, and the verdict good; a note says why the scatter is low.
  Spectrum sp = Periodogram(GaussianRecord([](double om) { return kA / (om * om); }, kN, kDx, 6), kDx,
                            Quantity::kCrossLevel);
  for (std::size_t k = 1; k < kN / 2; ++k) sp.density[k] = kA / std::pow(sp.frequency[k], 2) * (1 + 0.01 * ((k % 3) - 1.0));
  FitOptions o;
  o.band_cpm = std::array<double, 2>{0.01, 1.38};
  const RoughnessFit f = FitRoughness(sp, o);
  EXPECT_EQ(f.quality, FitQuality::kGood);
  EXPECT_NEAR(f.a / kA, 1.0, 0.01);
  EXPECT_LT(f.goodness.dispersion_p_below, 1e-6);
  bool noted = false;
  for (const std::string& n : f.notes) noted = noted || n.find("the bins scatter less than their dof say") != std::string::npos;
  EXPECT_TRUE(noted);
}

TEST(WindowNeighbourWeight, FollowsFromTheWindowsDftCoefficients) {
  // Hann (-1/4, 1/2, -1/4): (1/16) / (1/4 + 2/16) = 1/6; Hamming (-0.23, 0.54, -0.23): 0.0529 / 0.3974.
  EXPECT_NEAR(WindowNeighbourWeight(Window::kHann), 1.0 / 6, 1e-15);
  EXPECT_NEAR(WindowNeighbourWeight(Window::kHamming), 0.0529 / 0.3974, 1e-12);
  EXPECT_EQ(WindowNeighbourWeight(Window::kRectangular), 0.0);
}

TEST(WhittleFit, TheWindowsMainLobeIsInTheModel) {
  // A Hann-Welch record of an n = 4 law: the low bins hold their neighbours' power, high by
  // n (n + 1) / 6 / k^2 (3.3 / k^2: 37 % at bin 3). Modelled, the first bins of the default band
  // (3 onwards) scatter about 1; not modelled (weight 0), bin 3 is high by about that much.
  const double low = 1 / (256 * 0.1);
  const auto s = [low](double om) { return om < low ? 0.0 : 2e-8 / std::pow(om, 4); };
  const Spectrum sp = Welch(GaussianRecord(s, 128 * 201, 0.1, 8), 0.1, 256, Quantity::kVerticalProfile);
  FitOptions o;
  o.n = 4;
  o.bin_variance_inflation = kHannBinVarianceInflation;
  o.window_neighbour_weight = 1.0 / 6;
  const RoughnessFit with = FitRoughness(sp, o);
  o.window_neighbour_weight = 0;
  o.band_cpm = std::array<double, 2>{3 * low, 5.0};
  const RoughnessFit without = FitRoughness(sp, o);
  ASSERT_NEAR(with.residuals[0].omega_cpm, 3 * low, 1e-12);  // the default band starts at bin 3
  // nu ~ 380 per bin: r - 1 has sd 0.073; 0.25 is 3.4 of them.
  EXPECT_NEAR(with.residuals[0].ratio, 1.0, 0.25);
  EXPECT_NEAR(without.residuals[0].ratio, 1 + 20.0 / 6 / 9, 0.25);
  EXPECT_EQ(with.quality, FitQuality::kGood);
  EXPECT_NE(without.quality, FitQuality::kGood);
}

}  // namespace
}  // namespace trackride::fit
