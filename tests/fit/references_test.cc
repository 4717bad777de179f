// The reference data files and the comparison of fits with them.
#include "fit/references.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "core/units.h"

namespace trackride::fit {
namespace {

const ReferenceSet& Shipped() {
  static const ReferenceSet set = LoadReferences(std::filesystem::path(TRACKRIDE_SOURCE_DIR) / "data/references");
  return set;
}

const ReferenceSpectrum& Find(const std::string& id) {
  for (const auto& r : Shipped().spectra) {
    if (r.id == id) return r;
  }
  throw std::runtime_error("no reference " + id);
}

TEST(References, ShippedFilesHoldTheThesisValues) {
  // Values quoted in the thesis text (sections 3.3.4, 3.3.5, 3.4, 7.3.2; eq 5.28, 7.6).
  EXPECT_EQ(Find("thesis-cross-level-newly-laid").a, 3e-8);
  EXPECT_EQ(Find("thesis-cross-level-inferior").a, 2e-7);
  EXPECT_EQ(Find("thesis-vertical-newly-laid").a, 2e-8);
  EXPECT_EQ(Find("thesis-vertical-concrete").a, 5e-8);
  EXPECT_EQ(Find("thesis-vertical-surface-test-track").a, 3e-8);
  EXPECT_EQ(Find("br-jointed-vertical").a, 12e-9);
  EXPECT_EQ(Find("br-jointed-lateral").a, 4e-9);
  EXPECT_EQ(Find("br-jointed-cross-level").a, 7e-9);
  EXPECT_EQ(Find("br-jointed-cross-level").n, 3);
  EXPECT_TRUE(Find("thesis-lateral-gondola-estimate").estimate);
  EXPECT_FALSE(Find("fra-class-1-alignment").confirmed);
  EXPECT_TRUE(Find("fra-class-6-vertical").confirmed);
  EXPECT_EQ(Shipped().files.size(), 3u);
  for (const auto& f : Shipped().files) EXPECT_EQ(f.sha256.size(), 64u);
}

TEST(References, FraConversionToCyclesPerMetrePreservesVariance) {
  // S_cyc(Omega) dOmega = S_rad(w) dw, w = 2 pi Omega, cm^2 -> m^2: the variance in a band must
  // be the same computed either way. Independent midpoint sums on a fine log grid.
  const ReferenceSpectrum& r = Find("fra-class-4-vertical");
  const double k = 0.25, a = 0.5376, wc = 0.8245;  // source values (Hamid et al. 1983; docs/fit.md)
  const auto s_rad_m2 = [&](double w) { return 1e-4 * k * a * wc * wc / (w * w * (w * w + wc * wc)); };
  const double lo = 0.02, hi = 2.0;  // cycles/m
  const int steps = 200000;
  double var_cyc = 0, var_rad = 0;
  for (int i = 0; i < steps; ++i) {
    const double x0 = lo * std::pow(hi / lo, static_cast<double>(i) / steps);
    const double x1 = lo * std::pow(hi / lo, static_cast<double>(i + 1) / steps);
    const double xm = std::sqrt(x0 * x1);
    var_cyc += r.DensityAt(xm) * (x1 - x0);
    var_rad += s_rad_m2(2 * kPi * xm) * (2 * kPi * (x1 - x0));
  }
  EXPECT_NEAR(var_cyc / var_rad, 1.0, 1e-12);
  // High-frequency asymptote: a4 / Omega^4 with a4 = 1e-4 k A w_c^2 / (2 pi)^3 (the derived value
  // written in the file's comment); at 50 cycles/m the correction (1 + Omega_c^2/Omega^2) is 7e-6.
  const double a4 = 1e-4 * k * a * wc * wc / std::pow(2 * kPi, 3);
  EXPECT_NEAR(r.DensityAt(50) * std::pow(50, 4) / a4, 1.0, 1e-5);
}

RoughnessFit PowerFit(Quantity q, double a, double n) {
  RoughnessFit f;
  f.quantity = q;
  f.a = a;
  f.n = n;
  return f;
}

TEST(References, AFitEqualToAReferenceHasRatioOneAndOtherExponentsAreNotComparable) {
  // The thesis chart's bins 1 .. 127 (0.0109 .. 1.378 cycles/m), equal weights.
  std::vector<double> om, w;
  for (int k = 1; k <= 127; ++k) om.push_back(k / 92.16), w.push_back(2);
  const auto c = CompareWithReferences(PowerFit(Quantity::kCrossLevel, 6e-8, 2), om, w, Shipped());
  bool seen_newly = false, seen_br = false;
  for (const auto& x : c) {
    if (x.id == "thesis-cross-level-newly-laid") {
      seen_newly = true;
      ASSERT_TRUE(x.comparable);
      EXPECT_NEAR(x.ratio, 2.0, 1e-12);
      EXPECT_NEAR(x.shape_spread, 1.0, 1e-12);
    }
    if (x.id == "br-jointed-cross-level") {
      // n = 3 against an n = 2 fit: the shape differs by Omega, a factor 127 across the bins.
      seen_br = true;
      EXPECT_FALSE(x.comparable);
      EXPECT_NEAR(x.shape_spread, 127, 1e-9);
      EXPECT_FALSE(x.reason.empty());
    }
  }
  EXPECT_TRUE(seen_newly && seen_br);
}

TEST(References, FraIsComparableWithAnNFourFitOnlyWellAboveItsBreak) {
  const RoughnessFit f = PowerFit(Quantity::kVerticalProfile, 2e-8, 4);
  std::vector<double> high, low, w;
  for (int k = 0; k < 50; ++k) {
    high.push_back(0.5 + k * 0.01);   // 0.5 .. 0.99 cycles/m, Omega_c = 0.131
    low.push_back(0.02 + k * 0.01);   // 0.02 .. 0.51 cycles/m, across the break
    w.push_back(2);
  }
  const auto find = [](const std::vector<ReferenceComparison>& v, const std::string& id) {
    for (const auto& x : v) if (x.id == id) return x;
    throw std::runtime_error(id);
  };
  const auto hi = find(CompareWithReferences(f, high, w, Shipped()), "fra-class-6-vertical");
  const auto lo = find(CompareWithReferences(f, low, w, Shipped()), "fra-class-6-vertical");
  EXPECT_TRUE(hi.comparable);
  // There the reference is a4 / (Omega^4 (1 + Omega_c^2 / Omega^2)): its equivalent A lies
  // between a4 / 1.069 (at 0.5) and a4 / 1.018 (at 0.99).
  const double a4 = 1e-4 * 0.25 * 0.0339 * 0.8245 * 0.8245 / std::pow(2 * kPi, 3);
  EXPECT_GT(hi.a_reference, a4 / 1.069);
  EXPECT_LT(hi.a_reference, a4 / 1.018);
  EXPECT_FALSE(lo.comparable);
}

TEST(References, RejectsAUnitThatDoesNotMatchN) {
  const auto dir = std::filesystem::temp_directory_path() / "trackride_fit_bad_refs";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "bad.toml") << "[[reference]]\nid = \"x\"\nlabel = \"x\"\nquantity = \"cross_level\"\n"
                                     "form = \"power\"\nn = 2\na = 1e-8\na_unit = \"m^2 (cycles/m)^3\"\n"
                                     "citation = \"c\"\nconfirmed = true\nestimate = false\n";
  try {
    LoadReferences(dir);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().field, "a_unit");
    EXPECT_GT(e.where().line, 0);
  }
  std::filesystem::remove_all(dir);
}

// The thesis's chart bins (N = 256, 0.36 m): 1 .. 128 x 0.01085 cycles/m.
std::vector<double> ChartBins() {
  std::vector<double> om;
  for (int k = 1; k <= 128; ++k) om.push_back(k / (256 * 0.36));
  return om;
}

RoughnessFit CrossLevelFit(double a) {
  RoughnessFit f;
  f.quantity = Quantity::kCrossLevel;
  f.n = 2;
  f.a = a;
  return f;
}

TEST(Plausibility, AFitBetweenTheReferencesIsPlausibleWithItsBandRatios) {
  RoughnessFit f = CrossLevelFit(1e-7);
  AssessPlausibility(f, ChartBins(), Shipped(), Instrument::kTilt);
  EXPECT_TRUE(f.plausible);
  EXPECT_TRUE(f.plausibility_note.empty());
  EXPECT_EQ(f.plausibility_factor, kPlausibilityFactor);
  // Same law: the band ratio is A / A_ref exactly (1e-7 / 3e-8 for the newly laid track).
  bool seen = false;
  for (const auto& [id, r] : f.reference_band_ratios) {
    if (id != "thesis-cross-level-newly-laid") continue;
    seen = true;
    EXPECT_NEAR(r, 1e-7 / 3e-8, 1e-12);
  }
  EXPECT_TRUE(seen);
}

TEST(Plausibility, ATiltChartInDegreesDeclaredAsMradIsImplausibleAndTheSlipIsNamed) {
  // A cross-level chart in degrees declared as mrad: A = 3.3e-10 (a track of 1e-7 over
  // 17.45^2 = 304.6). The smoothest cross-level reference over the chart's bins is BR jointed
  // track (n = 3: 7e-9 / Omega^3), about 0.42 of the newly laid one (3e-8): 3.3e-10 is 1/38 of
  // it, beyond the factor 10.
  RoughnessFit f = CrossLevelFit(3.3e-10);
  AssessPlausibility(f, ChartBins(), Shipped(), Instrument::kTilt);
  EXPECT_FALSE(f.plausible);
  EXPECT_NE(f.plausibility_note.find("smoother than every reference spectrum"), std::string::npos);
  EXPECT_NE(f.plausibility_note.find("readings in deg declared as mrad (A 304.6 x too small)"), std::string::npos)
      << f.plausibility_note;
  // All five usual slips are listed with their factors, in A as k^2.
  for (const char* slip : {"mrad <-> deg 17.45 (304.6 in A)", "mrad <-> rad 1000 (1e6 in A)", "mm <-> m 1000 (1e6 in A)",
                           "ft <-> m 3.281 (10.76 in A)", "m/s2 <-> g 9.807 (96.17 in A)"}) {
    EXPECT_NE(f.plausibility_note.find(slip), std::string::npos) << slip;
  }
  // rad declared as mrad would make A 1e6 too small: it is not offered as the explanation here.
  EXPECT_EQ(f.plausibility_note.find("readings in rad declared as mrad"), std::string::npos);
}

TEST(Plausibility, ARecordInMradDeclaredAsDegreesIsImplausiblyRough) {
  RoughnessFit f = CrossLevelFit(3e-8 * 304.6);
  AssessPlausibility(f, ChartBins(), Shipped(), Instrument::kTilt);
  EXPECT_FALSE(f.plausible);
  EXPECT_NE(f.plausibility_note.find("rougher than every reference spectrum"), std::string::npos);
  EXPECT_NE(f.plausibility_note.find("readings in mrad declared as deg (A 304.6 x too large)"), std::string::npos)
      << f.plausibility_note;
}

TEST(Plausibility, WithoutAReferenceOfTheQuantityItIsNotAssessed) {
  RoughnessFit f = CrossLevelFit(1e-3);
  f.quantity = Quantity::kGauge;
  AssessPlausibility(f, ChartBins(), Shipped(), Instrument::kDirect);
  EXPECT_TRUE(f.plausible);
  EXPECT_EQ(f.plausibility_factor, 0);
  EXPECT_NE(f.plausibility_note.find("not checked"), std::string::npos);
}

}  // namespace
}  // namespace trackride::fit
