// fits.json: round trip, reproducible bytes, estimate marking.
#include "core/roughness.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.h"

namespace trackride {
namespace {

std::string Slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

FitsArtefact Sample() {
  FitsArtefact a;
  a.survey.colliery = "Shireoaks";
  a.survey.road = "drift";
  a.survey.date = "1983-06-23";
  a.survey.gauge_m = 0.762;
  RoughnessFit f;
  f.quantity = Quantity::kCrossLevel;
  f.channel = "xl";
  f.source = "xl.psd.json";
  f.method = "whittle_ml_free_n";
  f.exponent_mode = ExponentMode::kFree;
  f.n = 2.0123456789012345;
  f.n_ci95 = std::array<double, 2>{1.9, 2.1};
  f.a = 3.0000000000000004e-8;  // one ulp above 3e-8: must survive the round trip
  f.a_ci95 = {2.5e-8, 3.6e-8};
  f.a_ci_method = "profile_likelihood_n_free";
  f.band_cpm = {0.0108, 1.39};
  f.bins_cpm = {0.0108, 1.378};
  f.bins = 127;
  f.dof = 254;
  f.log_likelihood = -1234.5;
  f.goodness.dispersion_index = 1.01;
  f.goodness.ks_p_value = 0.4;
  NoiseFloorTest t;
  t.used = true;
  t.rule = NoiseFloorTestRule::kAuto;
  t.density = 1.1e-9;
  t.unit = "rad^2/(cycles/m)";
  t.share_top = 0.705;
  t.likelihood_ratio = 4.89;
  t.a_with = 3.0000000000000004e-8;
  t.a_without = 3.3e-8;
  t.a_ci95_without = {2.6e-8, 4.1e-8};
  f.noise_floor = t;
  f.content_edge = ContentEdge{.applied = true, .top_cpm = 0.9, .next_cpm = 0.91, .tail_ratio = 1e-3, .p_value = 1e-20};
  f.quality = FitQuality::kDoubtful;
  f.quality_reasons = {"the spectrum falls below the law"};
  f.goodness.verdict_p_value = 0.004;
  f.goodness.shape_test = ShapeTest::kSlope;
  f.plausible = false;
  f.plausibility_note = "too smooth";
  f.plausibility_factor = 10;
  f.reference_band_ratios = {{"thesis-cross-level-newly-laid", 0.011}};
  f.residuals.push_back({.omega_cpm = 0.0108, .density = 2e-4, .dof = 2, .model = 2.5e-4, .law = 2.4e-4,
                         .floor = 1e-5, .ratio = 0.8, .normal_score = -0.2});
  ReferenceComparison c;
  c.id = "thesis-cross-level-newly-laid";
  c.comparable = true;
  c.a_reference = 3e-8;
  c.ratio = 1.0000000000000002;
  c.shape_spread = 1.2;
  f.comparisons.push_back(c);
  c.id = "br-jointed-cross-level";
  c.comparable = false;
  c.reason = "different n";
  f.comparisons.push_back(c);
  a.fits.push_back(f);
  RoughnessFit lat = f;  // (an estimate has no residuals of its own; here it keeps them to test the CSV)
  lat.quantity = Quantity::kLateralAlignment;
  lat.estimated = true;
  lat.estimated_from = "cross_level";
  lat.estimate_factor = 100;
  lat.law = RoughnessLaw::kBroken;
  lat.break_cpm = 0.2;
  a.fits.push_back(lat);
  a.provenance = Json{{"command", "fit"}};
  return a;
}

TEST(FitsJson, RoundTripsBitIdenticallyAndRewritesTheSameBytes) {
  const auto dir = std::filesystem::temp_directory_path() / ("trackride_fits_json_test_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const FitsArtefact a = Sample();
  WriteFitsArtefact(dir, a);
  const std::string first = Slurp(dir / "fits.json");
  const FitsArtefact b = ReadFitsArtefact(dir / "fits.json");
  ASSERT_EQ(b.fits.size(), 2u);
  EXPECT_EQ(b.fits[0].a, a.fits[0].a);
  EXPECT_EQ(b.fits[0].n, a.fits[0].n);
  EXPECT_EQ(b.fits[0].comparisons[0].ratio, a.fits[0].comparisons[0].ratio);
  EXPECT_FALSE(b.fits[0].comparisons[1].comparable);
  EXPECT_TRUE(b.fits[1].estimated);
  EXPECT_EQ(*b.fits[1].break_cpm, 0.2);
  ASSERT_TRUE(b.fits[0].noise_floor.has_value());
  EXPECT_TRUE(b.fits[0].noise_floor->used);
  EXPECT_EQ(b.fits[0].noise_floor->density, 1.1e-9);
  EXPECT_EQ(b.fits[0].noise_floor->unit, "rad^2/(cycles/m)");
  EXPECT_EQ(b.fits[0].noise_floor->share_top, 0.705);
  EXPECT_EQ(b.fits[0].noise_floor->likelihood_ratio, 4.89);
  EXPECT_EQ(b.fits[0].noise_floor->a_without, 3.3e-8);
  ASSERT_TRUE(b.fits[0].content_edge.has_value());
  EXPECT_EQ(b.fits[0].content_edge->top_cpm, 0.9);
  EXPECT_EQ(b.fits[0].quality, FitQuality::kDoubtful);
  EXPECT_EQ(b.fits[0].goodness.verdict_p_value, 0.004);
  EXPECT_FALSE(b.fits[0].plausible);
  EXPECT_EQ(b.fits[0].reference_band_ratios, a.fits[0].reference_band_ratios);
  // The residuals go to residuals.csv, one row per bin, at full precision.
  const std::string csv = Slurp(dir / kResidualsFileName);
  EXPECT_EQ(csv, "fit,quantity,channel,frequency_cpm,density,dof,model,law,floor,ratio,normal_score\n"
                 "0,cross_level,xl,0.0108,2e-04,2,0.00025,0.00024,1e-05,0.8,-0.2\n"
                 "1,lateral_alignment,xl,0.0108,2e-04,2,0.00025,0.00024,1e-05,0.8,-0.2\n");
  ASSERT_EQ(b.fits[0].residuals.size(), 1u);  // read back from residuals.csv
  EXPECT_EQ(b.fits[0].residuals[0].normal_score, -0.2);
  WriteFitsArtefact(dir, b);
  EXPECT_EQ(Slurp(dir / "fits.json"), first);
  // The required members are spelled out.
  for (const char* key : {"\"quantity\"", "\"A\"", "\"n\"", "\"A_ci95\"", "\"band_cpm\"", "\"bins\"",
                          "\"dof\"", "\"method\"", "\"estimated\": true"}) {
    EXPECT_NE(first.find(key), std::string::npos) << key;
  }
  EXPECT_NE(first.find("\"A_unit\": \"m^2 (cycles/m)^" + FormatDouble(a.fits[0].n - 1) + "\""),
            std::string::npos);
  // A residuals.csv other than the one fits.json was written with is refused.
  std::ofstream(dir / kResidualsFileName, std::ios::app) << "0,cross_level,xl,1,1,2,1,1,0,1,0\n";
  try {
    ReadFitsArtefact(dir / "fits.json");
    ADD_FAILURE() << "expected ForeignFileError";
  } catch (const ForeignFileError& e) {
    EXPECT_EQ(e.where().field, "residuals_csv_sha256");
  }
  std::filesystem::remove_all(dir);
}

TEST(FitsJson, RejectsAMissingMemberNamingIt) {
  const auto dir = std::filesystem::temp_directory_path() / "trackride_fits_json_bad";
  std::filesystem::create_directories(dir);
  Json j = Json::parse(ToJson(Sample().fits[0]).dump());
  j.erase("A_ci95");
  try {
    RoughnessFitFromJson(j, "fits.json");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().field, "fits[].A_ci95");
  }
  std::filesystem::remove_all(dir);
}

TEST(RoughnessShape, BrokenLawIsContinuousAtTheBreak) {
  // eq 3.33: A/Omega^2 below, A Omega_c^2/Omega^4 above; both 1/Omega_c^2 at Omega_c.
  EXPECT_DOUBLE_EQ(RoughnessShape(RoughnessLaw::kBroken, 2, 0.2, 0.2), 25.0);
  EXPECT_NEAR(RoughnessShape(RoughnessLaw::kBroken, 2, 0.2, 0.2 * (1 + 1e-12)), 25.0, 1e-9);
  EXPECT_DOUBLE_EQ(RoughnessShape(RoughnessLaw::kBroken, 2, 0.2, 0.4), 0.04 / std::pow(0.4, 4));
}

TEST(RoundForPeople, KeepsAboutFourSignificantDigitsAndDropsTrailingZeros) {
  EXPECT_EQ(RoundForPeople(0.9), "0.9");
  EXPECT_EQ(RoundForPeople(2), "2");
  EXPECT_EQ(RoundForPeople(1.3888888), "1.389");
  EXPECT_EQ(RoundForPeople(0.010850694), "0.01085");
  EXPECT_EQ(RoundForPeople(236), "236");
  EXPECT_EQ(RoundForPeople(18136.4), "18136");
  EXPECT_EQ(RoundForPeople(3.0000000000000004e-8), "3e-8");
  EXPECT_EQ(RoundForPeople(3.14159e-8), "3.142e-8");
  EXPECT_EQ(RoundForPeople(-4.5e-98), "-4.5e-98");
  EXPECT_EQ(RoundForPeople(1e6), "1e6");
  EXPECT_EQ(RoundForPeople(0), "0");
}

}  // namespace
}  // namespace trackride
