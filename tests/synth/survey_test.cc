// The survey writer, the spec reader, the command and the committed samples.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include "core/csv.h"
#include "core/error.h"
#include "core/units.h"
#include "synth/synth.h"

namespace trackride::synth {
namespace {

namespace fs = std::filesystem;

fs::path TempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() /
                       ("trackride-synth-test-" + std::to_string(::getpid()) + "-" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string ReadAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void WriteText(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

SurveySpec TwoChannelSpec() {
  SurveySpec s;
  s.survey = {.colliery = "Ellington", .road = "Main arterial road", .date = "1983-10-04",
              .gauge_m = 0.762, .bed = "concrete"};
  s.seed = 99;
  ChannelSpec tilt;
  tilt.name = "cross-level";
  tilt.quantity = Quantity::kCrossLevel;
  tilt.instrument = Instrument::kTilt;
  tilt.law = {.a = 3e-8, .n = 2};
  tilt.half_base_m = 1.25;
  tilt.y_units = "deg";
  tilt.reading_noise = 0.002;
  s.channels.push_back(tilt);
  ChannelSpec axle;
  axle.name = "axle";
  axle.quantity = Quantity::kVerticalProfile;
  axle.instrument = Instrument::kAxleAccelerometer;
  axle.law = {.a = 5e-8, .n = 4};
  axle.format = ChannelFormat::kLogged;
  axle.by_time = true;
  axle.speed_mph = 21;
  axle.sample_step = 0.01;
  axle.x_units = "s";
  axle.length_m = 300;
  axle.omega_min_cpm = 0.01;
  axle.y_units = "g";
  axle.missing_runs = 3;
  s.channels.push_back(axle);
  return s;
}

nlohmann::json ReadJson(const fs::path& p) { return nlohmann::json::parse(ReadAll(p)); }

TEST(WriteSurvey, SameSpecGivesSameBytesAndAnotherSeedDiffers) {
  const fs::path a = TempDir("same-a"), b = TempDir("same-b"), c = TempDir("same-c");
  const SurveySpec spec = TwoChannelSpec();
  const std::vector<std::string> files = WriteSurvey(spec, a);
  WriteSurvey(spec, b);
  ASSERT_EQ(files.size(), 4u);
  for (const auto& f : files) EXPECT_EQ(ReadAll(a / f), ReadAll(b / f)) << f;
  SurveySpec other = spec;
  other.seed = 100;
  WriteSurvey(other, c);
  EXPECT_NE(ReadAll(a / "cross-level.csv"), ReadAll(c / "cross-level.csv"));
}

TEST(WriteSurvey, ManifestFollowsTheSurveySchema) {
  const fs::path dir = TempDir("manifest");
  WriteSurvey(TwoChannelSpec(), dir);
  const toml::table t = toml::parse_file((dir / "survey.toml").string());
  EXPECT_EQ(t["survey"]["colliery"].value_or(std::string()), "Ellington");
  EXPECT_EQ(t["survey"]["road"].value_or(std::string()), "Main arterial road");
  ASSERT_TRUE(t["survey"]["date"].is_date());
  EXPECT_EQ(t["survey"]["date"].as_date()->get(), (toml::date{1983, 10, 4}));
  EXPECT_DOUBLE_EQ(t["survey"]["gauge_m"].value_or(0.0), 0.762);
  EXPECT_EQ(t["survey"]["bed"].value_or(std::string()), "concrete");
  const toml::array& ch = *t["channel"].as_array();
  ASSERT_EQ(ch.size(), 2u);
  const toml::table& tilt = *ch[0].as_table();
  EXPECT_EQ(tilt["name"].value_or(std::string()), "cross-level");
  EXPECT_EQ(tilt["file"].value_or(std::string()), "cross-level.csv");
  EXPECT_EQ(tilt["quantity"].value_or(std::string()), "cross_level");
  EXPECT_EQ(tilt["instrument"].value_or(std::string()), "tilt");
  EXPECT_EQ(tilt["format"].value_or(std::string()), "chart");
  EXPECT_EQ(tilt["x"]["column"].value_or(std::string()), "distance");
  EXPECT_EQ(tilt["x"]["units"].value_or(std::string()), "m");
  EXPECT_EQ(tilt["y"]["column"].value_or(std::string()), "roll");
  EXPECT_EQ(tilt["y"]["units"].value_or(std::string()), "deg");
  EXPECT_DOUBLE_EQ(tilt["half_base_m"].value_or(0.0), 1.25);
  EXPECT_DOUBLE_EQ(tilt["spacing_m"].value_or(0.0), 0.36);
  const toml::table& axle = *ch[1].as_table();
  EXPECT_EQ(axle["format"].value_or(std::string()), "logged");
  EXPECT_EQ(axle["x"]["units"].value_or(std::string()), "s");
  EXPECT_EQ(axle["y"]["units"].value_or(std::string()), "g");
  EXPECT_TRUE(axle["speed_mph"].is_floating_point());
  EXPECT_DOUBLE_EQ(axle["speed_mph"].value_or(0.0), 21.0);
  EXPECT_FALSE(axle["half_base_m"]);
}

TEST(WriteSurvey, ChartHasUnevenPointsDuplicatesReversedRunsAndTheStatedNoise) {
  const fs::path dir = TempDir("chart");
  const SurveySpec spec = TwoChannelSpec();
  WriteSurvey(spec, dir);
  const nlohmann::json truth = ReadJson(dir / "truth.json")["channels"][0];
  const CsvColumns csv = ReadCsvColumns(dir / "cross-level.csv", "cross-level.csv", {"distance", "roll"});
  EXPECT_EQ(csv.header_line, 3);
  const auto& x = csv.values[0];
  const auto& y = csv.values[1];
  ASSERT_EQ(static_cast<std::int64_t>(x.size()), truth["record"]["rows"].get<std::int64_t>());
  const std::size_t points = truth["record"]["points"].get<std::size_t>();
  EXPECT_EQ(x.size(), points + 3);  // three duplicates (the default)
  auto row_of_line = [&](std::int64_t line) { return static_cast<std::size_t>(line - 4); };
  std::set<std::size_t> special;
  ASSERT_EQ(truth["record"]["duplicated_points"].size(), 3u);
  for (const auto& d : truth["record"]["duplicated_points"]) {
    const std::size_t r0 = row_of_line(d["lines"][0]), r1 = row_of_line(d["lines"][1]);
    EXPECT_EQ(x[r0], x[r1]);
    EXPECT_EQ(x[r0], d["x"].get<double>());
    EXPECT_NE(y[r0], y[r1]);  // a second reading, with its own noise
    special.insert(r1);
  }
  ASSERT_EQ(truth["record"]["reversed_runs"].size(), 2u);
  for (const auto& run : truth["record"]["reversed_runs"]) {
    const std::size_t r0 = row_of_line(run["lines"][0]), r1 = row_of_line(run["lines"][1]);
    EXPECT_EQ(r1 - r0 + 1, 3u);
    for (std::size_t r = r0; r < r1; ++r) EXPECT_GT(x[r], x[r + 1]);
    for (std::size_t r = r0; r <= r1 + 1; ++r) special.insert(r);  // and the step out of the run
  }
  // Everywhere else x increases, with uneven steps around point_spacing_m = 0.18 m.
  double min_step = 1e9, max_step = 0;
  for (std::size_t r = 1; r < x.size(); ++r) {
    if (special.contains(r)) continue;
    EXPECT_GT(x[r], x[r - 1]) << "row " << r;
    min_step = std::min(min_step, x[r] - x[r - 1]);
    max_step = std::max(max_step, x[r] - x[r - 1]);
  }
  EXPECT_LT(min_step, 0.18 * 0.6);
  EXPECT_GT(max_step, 0.18 * 1.4);
  // Reading noise: y (deg) minus the noiseless reading at the same x. With N rows of
  // independent N(0, sigma^2) noise the sample variance s^2 has s^2/sigma^2 ~ chi2_N / N,
  // standard deviation sqrt(2/N) (N ~ 512: 0.063): accept 5 of them. Its mean: 5 sigma/sqrt(N).
  const Irregularity u(PlanChannel(spec, 0).irregularity);
  const std::vector<double> clean = u.Measure(PlanChannel(spec, 0).geometry, x);
  const double deg = kPi / 180, sigma = 0.002;
  double sum = 0, sum2 = 0;
  for (std::size_t r = 0; r < x.size(); ++r) {
    const double e = y[r] - clean[r] / deg;
    sum += e;
    sum2 += e * e;
  }
  const double n = static_cast<double>(x.size());
  EXPECT_NEAR(sum / n, 0, 5 * sigma / std::sqrt(n));
  EXPECT_NEAR(sum2 / n / (sigma * sigma), 1, 5 * std::sqrt(2 / n));
  EXPECT_DOUBLE_EQ(truth["noise"]["sigma"].get<double>(), 0.002);
  EXPECT_EQ(truth["noise"]["units"], "deg");
}

TEST(WriteSurvey, LoggedRecordIsUniformInTimeWithTheStatedMissingRuns) {
  const fs::path dir = TempDir("logged");
  const SurveySpec spec = TwoChannelSpec();
  WriteSurvey(spec, dir);
  const nlohmann::json truth = ReadJson(dir / "truth.json")["channels"][1];
  const CsvColumns csv = ReadCsvColumns(dir / "axle.csv", "axle.csv", {"time", "accel"});
  const auto& t = csv.values[0];
  const auto& y = csv.values[1];
  // 300 m at 21 mph (9.3878 m/s) sampled every 0.01 s: round(300 / 0.093878) = 3196 samples.
  EXPECT_EQ(t.size(), 3196u);
  for (std::size_t i = 0; i < t.size(); ++i) ASSERT_DOUBLE_EQ(t[i], 0.01 * static_cast<double>(i));
  std::set<std::size_t> missing;
  ASSERT_EQ(truth["record"]["missing_runs"].size(), 3u);
  for (const auto& run : truth["record"]["missing_runs"]) {
    EXPECT_EQ(run["samples"], 3);
    for (std::int64_t line = run["lines"][0]; line <= run["lines"][1].get<std::int64_t>(); ++line) {
      missing.insert(static_cast<std::size_t>(line - 4));
    }
  }
  EXPECT_EQ(missing.size(), 9u);
  // No noise was asked for: each written value is the reading in g at x = V t, exactly as
  // the direct (non-FFT) evaluation gives it, to rounding.
  const ChannelPlan plan = PlanChannel(spec, 1);
  const Irregularity u(plan.irregularity);
  std::vector<double> x(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) x[i] = static_cast<double>(i) * plan.step_m;
  const std::vector<double> clean = u.Measure(plan.geometry, x);
  double peak = 0;
  for (double v : clean) peak = std::max(peak, std::abs(v));
  for (std::size_t i = 0; i < t.size(); ++i) {
    EXPECT_EQ(IsMissing(y[i]), missing.contains(i)) << "row " << i;
    if (!IsMissing(y[i])) {
      ASSERT_NEAR(y[i] * kStandardGravity_mps2, clean[i], 1e-11 * peak) << i;
    }
  }
}

TEST(WriteSurvey, TruthStatesTheLawBandGeometryAndExactVariances) {
  const fs::path dir = TempDir("truth");
  const SurveySpec spec = TwoChannelSpec();
  WriteSurvey(spec, dir);
  const nlohmann::json truth = ReadJson(dir / "truth.json");
  EXPECT_EQ(truth["seed"], 99);
  const nlohmann::json& tilt = truth["channels"][0];
  EXPECT_EQ(tilt["law"]["a"].get<double>(), 3e-8);
  EXPECT_EQ(tilt["law"]["a_units"], "m^2 (cycles/m)^1");
  EXPECT_EQ(tilt["law"]["n"].get<double>(), 2);
  EXPECT_EQ(tilt["geometry"]["half_base_m"].get<double>(), 1.25);
  EXPECT_EQ(tilt["geometry"]["gauge_m"].get<double>(), 0.762);
  // Defaults: period 2 x 92.16 m, band from 1/92.16 to the grid's Nyquist 1/(2 x 0.36).
  const double period = tilt["period_m"].get<double>();
  EXPECT_DOUBLE_EQ(period, 184.32);
  EXPECT_DOUBLE_EQ(tilt["band_cpm"][0].get<double>(), 2 / 184.32);
  EXPECT_DOUBLE_EQ(tilt["band_cpm"][1].get<double>(), 256 / 184.32);
  // Exact variances from the closed forms: sum over k of S(k/L)/L and |H|^2 S(k/L)/L.
  double track = 0, reading = 0;
  for (int k = 2; k <= 256; ++k) {
    const double omega = k / period, s = 3e-8 / (omega * omega) / period;
    const double h = std::cos(kTwoPi * omega * 1.25) / 0.762;
    track += s;
    reading += h * h * s;
  }
  EXPECT_NEAR(tilt["track_variance_m2"].get<double>(), track, 1e-12 * track);
  EXPECT_NEAR(tilt["reading_variance"].get<double>(), reading, 1e-12 * reading);
  EXPECT_EQ(tilt["reading_units"], "rad");
  const nlohmann::json& axle = truth["channels"][1];
  EXPECT_EQ(axle["source_axis"], "time");
  EXPECT_NEAR(axle["geometry"]["speed_mps"].get<double>(), 21 * 0.44704, 1e-12);
  EXPECT_EQ(axle["geometry"]["axle_follows_rail"], true);
  EXPECT_EQ(axle["law"]["a_units"], "m^2 (cycles/m)^3");
}

TEST(WriteSurvey, RefusesAReadingNoTrackCanHave) {
  SurveySpec spec = TwoChannelSpec();
  spec.channels.resize(1);
  spec.channels[0].law.a = 1e-2;  // a roll of tens of degrees
  const fs::path dir = TempDir("implausible");
  try {
    WriteSurvey(spec, dir);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().field, "channel[1].a");
  }
  EXPECT_FALSE(fs::exists(dir / "survey.toml"));
}

// ---------------------------------------------------------------------------------------------
constexpr const char* kGoodSpec = R"(seed = 5
[survey]
colliery = "Blidworth"
road = "Abdy seam"
date = 1982-08-03
gauge_m = 0.762

[[channel]]
name = "cross-level"
quantity = "cross_level"
instrument = "tilt"
a = 3e-8
n = 2
half_base_m = 1.25
y_units = "deg"
)";

InputError ReadError(const std::string& text, const std::string& name) {
  const fs::path p = TempDir("spec-" + name) / "synth.toml";
  WriteText(p, text);
  try {
    ReadSurveySpec(p);
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, p.string());
    return e;
  }
  ADD_FAILURE() << "expected an InputError for " << name;
  return InputError({}, "");
}

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

TEST(ReadSurveySpec, ReadsAGoodSpecWithItsDefaults) {
  const fs::path p = TempDir("spec-good") / "synth.toml";
  WriteText(p, kGoodSpec);
  const SurveySpec s = ReadSurveySpec(p);
  EXPECT_EQ(s.seed, 5u);
  EXPECT_EQ(s.survey.date, "1982-08-03");
  ASSERT_EQ(s.channels.size(), 1u);
  EXPECT_EQ(s.channels[0].format, ChannelFormat::kChart);
  EXPECT_DOUBLE_EQ(s.channels[0].grid_spacing_m, 0.36);
  EXPECT_EQ(s.channels[0].y_units, "deg");
  EXPECT_EQ(PlanChannel(s, 0).y_column, "roll");
}

TEST(ReadSurveySpec, BadSpecsNameTheKeyAndLine) {
  struct Case {
    std::string name, text, field;
    std::int64_t line;
  };
  const std::vector<Case> cases = {
      {"missing-a", Replace(kGoodSpec, "a = 3e-8\n", ""), "channel[1].a", 8},
      {"unknown-key", Replace(kGoodSpec, "n = 2\n", "n = 2\nhalfbase = 1\n"), "channel[1].halfbase", 14},
      {"bad-instrument", Replace(kGoodSpec, "\"tilt\"", "\"tilter\""), "channel[1].instrument", 11},
      {"wrong-quantity", Replace(kGoodSpec, "\"cross_level\"", "\"vertical_profile\""), "channel[1].quantity", 10},
      {"no-half-base", Replace(kGoodSpec, "half_base_m = 1.25\n", ""), "channel[1].half_base_m", 8},
      {"string-number", Replace(kGoodSpec, "a = 3e-8", "a = \"3e-8\""), "channel[1].a", 12},
      {"bad-units", Replace(kGoodSpec, "\"deg\"", "\"mm\""), "channel[1].y_units", 15},
      {"no-gauge", Replace(kGoodSpec, "gauge_m = 0.762\n", ""), "survey.gauge_m", 2},
      {"bad-date", Replace(kGoodSpec, "1982-08-03", "\"3.8.82\""), "survey.date", 5},
      {"no-channel", std::string(kGoodSpec).substr(0, std::string(kGoodSpec).find("[[channel]]")), "channel", 1},
  };
  for (const Case& c : cases) {
    const InputError e = ReadError(c.text, c.name);
    EXPECT_EQ(e.where().field, c.field) << c.name << ": " << e.what();
    EXPECT_EQ(e.where().line, c.line) << c.name << ": " << e.what();
    EXPECT_FALSE(e.problem().empty());
  }
  const InputError syntax = ReadError("seed = 5\n[survey\n", "syntax");
  EXPECT_EQ(syntax.where().line, 2) << syntax.what();
}

// ---------------------------------------------------------------------------------------------
int RunTrackride(const std::string& args, const fs::path& output) {
  const std::string command = std::string(TRACKRIDE_BINARY) + " " + args + " >" + output.string() + " 2>&1";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(SynthCommand, WritesTheRunPrintsWhereAndMapsErrorsToExitCodes) {
  const fs::path dir = TempDir("command");
  WriteText(dir / "synth.toml", kGoodSpec);
  EXPECT_EQ(RunTrackride("synth " + (dir / "synth.toml").string() + " --out " + (dir / "run").string() + " --seed 8",
                dir / "out.txt"), 0)
      << ReadAll(dir / "out.txt");
  EXPECT_NE(ReadAll(dir / "out.txt").find((dir / "run" / "survey.toml").string()), std::string::npos);
  EXPECT_EQ(ReadJson(dir / "run" / "truth.json")["seed"], 8);
  EXPECT_EQ(ReadJson(dir / "run" / "truth.json")["provenance"]["inputs"][0]["path"], "synth.toml");
  WriteText(dir / "bad.toml", Replace(kGoodSpec, "a = 3e-8\n", ""));
  EXPECT_EQ(RunTrackride("synth " + (dir / "bad.toml").string() + " --out " + (dir / "bad").string(), dir / "bad.txt"), 2);
  EXPECT_NE(ReadAll(dir / "bad.txt").find("channel[1].a"), std::string::npos) << ReadAll(dir / "bad.txt");
  EXPECT_FALSE(fs::exists(dir / "bad" / "survey.toml"));
  EXPECT_EQ(RunTrackride("synth " + (dir / "synth.toml").string() + " --out " + (dir / "neg").string() +
                             " --seed -1", dir / "seed.txt"), 2);
  EXPECT_NE(ReadAll(dir / "seed.txt").find("--seed"), std::string::npos) << ReadAll(dir / "seed.txt");
  EXPECT_EQ(RunTrackride("synth " + (dir / "synth.toml").string(), dir / "usage.txt"), 1);  // no --out
  EXPECT_EQ(RunTrackride("synth --help", dir / "help.txt"), 0);
  const std::string help = ReadAll(dir / "help.txt");
  for (const char* option : {"--out", "--seed", "--spec", "cycles/m"}) {
    EXPECT_NE(help.find(option), std::string::npos) << option;
  }
}

TEST(Samples, RegenerateByteIdenticalFromTheirSpecs) {
  const fs::path samples = fs::path(TRACKRIDE_SOURCE_DIR) / "samples";
  std::set<std::pair<std::string, std::string>> roads;
  std::set<std::string> collieries;
  int count = 0;
  std::vector<fs::path> folders;
  for (const auto& entry : fs::directory_iterator(samples)) {
    if (entry.is_directory() && fs::exists(entry.path() / "synth.toml")) folders.push_back(entry.path());
  }
  std::sort(folders.begin(), folders.end());
  for (const fs::path& folder : folders) {
    ++count;
    const std::string name = folder.filename().string();
    const fs::path out = TempDir("sample-" + name);
    ASSERT_EQ(RunTrackride("synth " + (folder / "synth.toml").string() + " --out " + (out / "run").string(),
                  out / "log.txt"), 0)
        << ReadAll(out / "log.txt");
    std::set<std::string> generated, committed;
    for (const auto& f : fs::directory_iterator(out / "run")) generated.insert(f.path().filename().string());
    for (const auto& f : fs::directory_iterator(folder)) committed.insert(f.path().filename().string());
    committed.erase("synth.toml");
    generated.erase(".trackride-folder.json");  // what the folder holds; not committed with the samples
    EXPECT_EQ(generated, committed) << name;
    for (const std::string& f : generated) {
      EXPECT_TRUE(ReadAll(out / "run" / f) == ReadAll(folder / f)) << name << "/" << f << " differs";
      EXPECT_LT(fs::file_size(folder / f), 1u << 20) << name << "/" << f;
    }
    const toml::table survey = toml::parse_file((folder / "survey.toml").string());
    roads.insert({survey["survey"]["colliery"].value_or(std::string()),
                  survey["survey"]["road"].value_or(std::string())});
    collieries.insert(survey["survey"]["colliery"].value_or(std::string()));
  }
  EXPECT_GE(count, 3);
  EXPECT_GE(roads.size(), 3u);
  EXPECT_GE(collieries.size(), 2u);
}

}  // namespace
}  // namespace trackride::synth
