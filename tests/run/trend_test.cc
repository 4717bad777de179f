// Road trends of trackride run: the weighted least squares of ln A against the survey date
// (closed forms, and the coverage of its interval over seeded trials), dates as years, and an
// archive of one road surveyed yearly by trackride synth with A growing at a known rate.
#include "tests/common/trackride_run.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <random>
#include <unistd.h>

#include "pipeline/run.h"
#include "pipeline/run_tables.h"

namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;
using trackride::pipeline::DateOfDecimalYear;
using trackride::pipeline::DecimalYear;
using trackride::pipeline::FitRate;
using trackride::testing::CommandRun;
using trackride::testing::Slurp;
using trackride::testing::Trackride;

TEST(FitRate, ExactLineIsRecoveredWithTheWeightsStandardError) {
  // y = 2 + 0.5 (t - 2000) with sd 0.1, 0.2, 0.1: the rate exact, chi2 0, and its standard
  // error 1 / sqrt(sum w (t - tbar)^2) (no inflation: the scatter is not above the sd).
  const std::vector<double> t{2000, 2001, 2003}, sd{0.1, 0.2, 0.1};
  std::vector<double> y;
  for (double x : t) y.push_back(2 + 0.5 * (x - 2000));
  const auto r = FitRate(t, y, sd);
  ASSERT_TRUE(r);
  EXPECT_NEAR(r->rate, 0.5, 1e-12);
  EXPECT_NEAR(r->chi2, 0, 1e-20);
  const double w[] = {100, 25, 100};
  const double tbar = (w[0] * 2000 + w[1] * 2001 + w[2] * 2003) / (w[0] + w[1] + w[2]);
  double stt = 0;
  for (int i = 0; i < 3; ++i) stt += w[i] * (t[i] - tbar) * (t[i] - tbar);
  EXPECT_NEAR(r->rate_se, 1 / std::sqrt(stt), 1e-12);
  EXPECT_NEAR(r->rate_ci95[1] - r->rate, 1.959963984540054 * r->rate_se, 1e-12);
  EXPECT_TRUE(r->significant);
  EXPECT_FALSE(FitRate({2000}, {1}, {1}));              // one point
  EXPECT_FALSE(FitRate({2000, 2000}, {1, 2}, {1, 1}));  // one date
  EXPECT_FALSE(FitRate({2000, 2001}, {1, 2}, {0, 1}));  // no weight
}

TEST(FitRate, IntervalCoversTheTrueRateInNinetyFivePercentOfSeededTrials) {
  // Six yearly points, each with its own known sd, Gaussian errors: the 95 % interval covers the
  // true rate in 95 % of trials (binomial sd over 4000 trials: 0.34 %; tolerance 4 sd).
  std::mt19937_64 rng(7);
  std::normal_distribution<double> z(0, 1);  // only the coverage is asserted, not a sequence
  const double rate = 0.3;
  int covered = 0, covered_inflated = 0;
  const int trials = 4000;
  for (int k = 0; k < trials; ++k) {
    std::vector<double> t, y, sd, y2;
    for (int i = 0; i < 6; ++i) {
      t.push_back(1990 + i);
      sd.push_back(0.1 + 0.05 * (i % 3));
      y.push_back(-17 + rate * i + sd.back() * z(rng));
      y2.push_back(-17 + rate * i + 2 * sd.back() * z(rng));  // the stated sd too small by 2
    }
    const auto r = FitRate(t, y, sd), r2 = FitRate(t, y2, sd);
    covered += r->rate_ci95[0] <= rate && rate <= r->rate_ci95[1];
    covered_inflated += r2->rate_ci95[0] <= rate && rate <= r2->rate_ci95[1];
  }
  // The interval is from the weights (or wider where the scatter is larger): at least 95 %.
  EXPECT_GT(covered / double(trials), 0.95 - 4 * 0.0034);
  // Understated deviations: the scatter widens the interval (Student's t); without it, coverage
  // would be about 68 %.
  EXPECT_GT(covered_inflated / double(trials), 0.93);
}

TEST(DecimalYear, DatesAndBack) {
  EXPECT_DOUBLE_EQ(*DecimalYear("1970-01-01"), 1970);
  EXPECT_NEAR(*DecimalYear("2000-01-01"), 1970 + 10957 / 365.25, 1e-12);  // 10957 days
  EXPECT_FALSE(DecimalYear("1983-13-01"));
  EXPECT_FALSE(DecimalYear("yesterday"));
  for (const char* d : {"1983-10-04", "2000-02-29", "2024-12-31", "1969-07-20"}) {
    EXPECT_EQ(DateOfDecimalYear(*DecimalYear(d)), d);
  }
}

// One road surveyed every year, its cross-level A = A0 exp(rate k) in year k, each survey made by
// trackride synth with a Gaussian track (Rayleigh amplitudes) and its own seed.
TEST(RoadTrend, RateIntervalOfAYearlySurveyedRoadCoversTheTrueRate) {
  const fs::path root = fs::temp_directory_path() / ("trackride_run_trend_" + std::to_string(::getpid()));
  fs::remove_all(root);
  fs::create_directories(root / "archive");
  const double a0 = 1e-7, rate = 0.25;  // ln A per year
  const int years = 6;
  for (int k = 0; k < years; ++k) {
    const fs::path spec = root / ("spec" + std::to_string(k) + ".toml");
    std::ofstream(spec) << "seed = " << 1000 + k << "\n[survey]\ncolliery = \"Trend\"\nroad = \"Yearly road\"\ndate = "
                        << 2000 + k << "-06-01\ngauge_m = 0.762\n\n[[channel]]\nname = \"cross-level\"\n"
                        << "quantity = \"cross_level\"\ninstrument = \"tilt\"\na = " << a0 * std::exp(rate * k)
                        << "\nn = 2\nformat = \"chart\"\nlength_m = 184.32\nhalf_base_m = 1.25\npoint_spacing_m = 0.18\n"
                        << "jitter = 0.5\ngrid_spacing_m = 0.36\nx_units = \"m\"\nx_resolution = 0.001\ny_units = \"deg\"\n"
                        << "y_resolution = 0.0001\nreading_noise = 0.001\nrandom_amplitudes = true\n"
                        << "\n[[channel]]\nname = \"gradient\"\nquantity = \"vertical_profile\"\ninstrument = \"gradient\"\n"
                        << "a = " << 5e-8 * std::exp(rate * k) << "\nn = 4\nformat = \"chart\"\nlength_m = 184.32\n"
                        << "half_base_m = 1.25\npoint_spacing_m = 0.18\njitter = 0.5\ngrid_spacing_m = 0.36\nx_units = \"m\"\n"
                        << "x_resolution = 0.001\ny_units = \"deg\"\ny_resolution = 0.0001\nreading_noise = 0.002\n"
                        << "random_amplitudes = true\n";
    const CommandRun s = Trackride("synth " + spec.string() + " --out " + (root / "archive" / std::to_string(2000 + k)).string());
    ASSERT_EQ(s.code, 0) << s.out;
  }
  const CommandRun r = Trackride("run " + (root / "archive").string() + " --out " + (root / "out").string() +
                                 " --quiet --speeds.class two_axle_car");
  ASSERT_EQ(r.code, 0) << r.out;
  const Json roads = Json::parse(Slurp(root / "out" / "roads.json"));
  ASSERT_EQ(roads["roads"].size(), 1u);
  const Json& road = roads["roads"][0];
  EXPECT_EQ(road["surveys"].size(), static_cast<std::size_t>(years));
  const Json* trend = nullptr;
  for (const Json& t : road["trends"]) {
    if (t["quantity"] == "cross_level") trend = &t;
  }
  ASSERT_NE(trend, nullptr) << road.dump(1);
  ASSERT_EQ((*trend)["points"].size(), static_cast<std::size_t>(years));
  const double lo = (*trend)["rate_ci95_per_year"][0], hi = (*trend)["rate_ci95_per_year"][1];
  std::cout << "fitted rate " << (*trend)["rate_ln_A_per_year"] << " per year, 95 % [" << lo << ", " << hi
            << "], truth " << rate << "\n";
  EXPECT_LE(lo, rate);
  EXPECT_GE(hi, rate);
  EXPECT_TRUE((*trend)["significant"].get<bool>());
  // The speed falls as the road gets rougher, and the table says from when it would be below
  // the posted limit it holds now: after the latest survey.
  const Json& row = road["rows"][0];
  ASSERT_TRUE(row["permissible_mph"].is_number()) << row.dump(1);
  EXPECT_LT(row["change_mph"].get<double>(), 0) << row.dump(1);
  ASSERT_TRUE(row["forecast"]["drops_on"].is_string()) << row.dump(1);
  EXPECT_GE(row["forecast"]["drops_on"].get<std::string>(), "2005-06-01");
  EXPECT_LE(row["forecast"]["limit_mph"].get<double>(), row["permissible_mph"].get<double>());
  // The page plots it: a chart per trend and one of the speeds.
  const std::string html = Slurp(root / "out" / "roads.html");
  EXPECT_THAT(html, ::testing::HasSubstr("Yearly road"));
  EXPECT_THAT(html, ::testing::HasSubstr("data-chart=\"plot-1\""));
  if (std::getenv("TRACKRIDE_KEEP_TEST_DIRS") == nullptr) fs::remove_all(root);
}

}  // namespace
