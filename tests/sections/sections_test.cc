// A road in sections, end to end through trackride process: the road is two synthetic halves
// (trackride synth), the second with four times the first's roughness A, joined into one record.
#include "tests/common/trackride_run.h"

#include <gtest/gtest.h>
#include <gmock/gmock.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using Json = nlohmann::json;
using trackride::testing::Slurp;
using trackride::testing::Trackride;

constexpr double kHalfM = 400;      // length of each half
constexpr double kSmoothA = 5e-8;   // m^2 (cycles/m)^3, vertical profile, n = 4 (Ellington, thesis Fig 3.10)
constexpr double kRoughFactor = 4;  // the second half's A over the first's

std::string Spec(double a, int seed) {
  std::ostringstream s;
  s << "seed = " << seed << "\n[survey]\ncolliery = \"Synthetic\"\nroad = \"Two halves\"\ndate = 1983-10-04\n"
    << "gauge_m = 0.762\n[[channel]]\nname = \"gradient\"\nquantity = \"vertical_profile\"\ninstrument = \"gradient\"\n"
    << "a = " << a << "\nn = 4\nformat = \"logged\"\nlength_m = " << kHalfM << "\nhalf_base_m = 1.25\n"
    << "sample_step = 0.25\nrandom_amplitudes = true\n";
  return s.str();
}

// The data rows of a synth CSV (after its two comment lines and header).
std::vector<std::string> Rows(const fs::path& csv, std::string* header) {
  std::istringstream in(Slurp(csv));
  std::vector<std::string> rows;
  std::string line;
  for (int i = 0; i < 3 && std::getline(in, line); ++i) *header += line + "\n";
  while (std::getline(in, line)) rows.push_back(line);
  return rows;
}

class Sections : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() / ("trackride_sections_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
    for (const auto& [name, a, seed] : {std::tuple{"smooth", kSmoothA, 11}, {"rough", kRoughFactor * kSmoothA, 12}}) {
      std::ofstream(root_ / (std::string(name) + ".toml")) << Spec(a, seed);
      const auto r = Trackride("synth " + (root_ / (std::string(name) + ".toml")).string() + " --out " +
                               (root_ / name).string());
      ASSERT_EQ(r.code, 0) << r.out;
    }
    // The road: the smooth half, then the rough one moved on by kHalfM.
    fs::copy(root_ / "smooth", root_ / "road", fs::copy_options::recursive);
    std::string header, ignored;
    const auto smooth = Rows(root_ / "smooth" / "gradient.csv", &header);
    const auto rough = Rows(root_ / "rough" / "gradient.csv", &ignored);
    std::ofstream csv(root_ / "road" / "gradient.csv");
    csv << header;
    for (const std::string& row : smooth) csv << row << "\n";
    for (const std::string& row : rough) {
      const std::size_t comma = row.find(',');
      csv << std::stod(row.substr(0, comma)) + kHalfM << row.substr(comma) << "\n";
    }
  }
  static void TearDownTestSuite() {
    if (std::getenv("TRACKRIDE_KEEP_TEST_DIRS") == nullptr) fs::remove_all(root_);
  }
  // The road's survey with `extra` appended to its manifest.
  static fs::path Road(const std::string& name, const std::string& extra) {
    const fs::path dir = root_ / name;
    fs::remove_all(dir);
    fs::copy(root_ / "road", dir, fs::copy_options::recursive);
    std::ofstream(dir / "survey.toml", std::ios::app) << extra;
    return dir;
  }
  static Json Process(const fs::path& survey, const std::string& options, const std::string& out) {
    const auto r = Trackride("process " + survey.string() + " --out " + (root_ / out).string() +
                             " --quiet --speeds.class two_axle_locomotive " + options);
    EXPECT_EQ(r.code, 0) << r.out;
    return Json::parse(Slurp(root_ / out / "speeds.json"));
  }
  static fs::path root_;
};
fs::path Sections::root_;

// The section's fitted vertical profile: A's 95 % interval from its fits.json.
std::array<double, 2> Interval(const fs::path& run, const Json& section) {
  const Json fits = Json::parse(Slurp(run / section["fits"].get<std::string>()));
  for (const Json& f : fits["fits"]) {
    if (f["quantity"] == "vertical_profile") return {f["A_ci95"][0].get<double>(), f["A_ci95"][1].get<double>()};
  }
  ADD_FAILURE() << "no vertical_profile fit in " << section["fits"];
  return {0, 0};
}

TEST_F(Sections, NamedSectionsFindTheRoughHalfAndRestrictIt) {
  const fs::path survey = Road("named", "\n[[section]]\nname = \"smooth half\"\nfrom_m = 0\nto_m = 400\n"
                                        "\n[[section]]\nname = \"rough half\"\nfrom_m = 400\nto_m = 800\n");
  // A train longer than either half: the line speed is the higher half's, the other restricted.
  const Json j = Process(survey, "--section-train-m 500", "named-run");
  const Json& s = j["sections"]["sections"];
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0]["name"], "smooth half");
  EXPECT_EQ(s[1]["name"], "rough half");
  const auto smooth = Interval(root_ / "named-run", s[0]), rough = Interval(root_ / "named-run", s[1]);
  EXPECT_LT(smooth[1], rough[0]) << "the halves' 95 % intervals of A separate";
  // Each interval covers its half's true A (the synth's law); 95 % each, so this may fail 1 in 10 seeds: seeded.
  EXPECT_LE(smooth[0], kSmoothA);
  EXPECT_GE(smooth[1], kSmoothA);
  EXPECT_LE(rough[0], kRoughFactor * kSmoothA);
  EXPECT_GE(rough[1], kRoughFactor * kSmoothA);

  const Json& p = j["sections"]["profiles"][0];
  const double line = p["line_speed"]["mph"].get<double>();
  const double v_smooth = s[0]["classes"][0]["permissible"]["mph"].get<double>();
  const double v_rough = s[1]["classes"][0]["permissible"]["mph"].get<double>();
  EXPECT_LT(v_rough, v_smooth);
  EXPECT_DOUBLE_EQ(line, v_smooth);
  std::vector<Json> section_restrictions;
  for (const Json& r : p["restrictions"]) {
    if (r["kind"] == "section") section_restrictions.push_back(r);
  }
  ASSERT_EQ(section_restrictions.size(), 1u) << p.dump(1);
  EXPECT_EQ(section_restrictions[0]["from_m"].get<double>(), 400);
  EXPECT_EQ(section_restrictions[0]["to_m"].get<double>(), 800);
  EXPECT_DOUBLE_EQ(section_restrictions[0]["speed"]["mph"].get<double>(), v_rough);
  EXPECT_THAT(section_restrictions[0]["governing"].get<std::string>(), HasSubstr("ride"));
  // Where to repair: the rough half, and repairing it to the median (of two: the smooth half's
  // A, the lower middle) lifts it to the line speed.
  ASSERT_FALSE(p["repair"].empty());
  EXPECT_EQ(p["repair"][0]["section"], "rough half");
  EXPECT_NEAR(p["repair"][0]["local_gain_mph"].get<double>(), v_smooth - v_rough, 1e-9);

  // The section speed at the conservative end of the interval is never above that at the fitted A.
  for (const Json& x : s) {
    for (const Json& c : x["classes"]) {
      EXPECT_LE(c["permissible"]["mph"].get<double>(), c["at_fitted_A"]["mph"].get<double>()) << x["name"];
    }
  }
  // The whole-road rows are there too, and one row per section and class.
  const std::string csv = Slurp(root_ / "named-run" / "speeds.csv");
  EXPECT_THAT(csv, HasSubstr(",rough half,400,800,"));
  EXPECT_THAT(csv, HasSubstr(",smooth half,0,400,"));
  EXPECT_THAT(Slurp(root_ / "named-run" / "speeds.md"), HasSubstr("## Speed profile by section"));
  // The report: the profile along the chainage and the table of restrictions.
  const std::string report = Slurp(root_ / "named-run" / "report.html");
  EXPECT_THAT(report, HasSubstr("Speed profile along the road"));
  EXPECT_THAT(report, HasSubstr("speed profile along the chainage"));
  EXPECT_THAT(report, HasSubstr("<td>rough half</td>"));
}

TEST_F(Sections, FixedLengthSectionsSeparateAtTheChange) {
  const Json j = Process(root_ / "road", "--section-m 200 --section-train-m 1000", "fixed");
  const Json& s = j["sections"]["sections"];
  ASSERT_EQ(s.size(), 4u);
  std::vector<std::array<double, 2>> ci;
  for (const Json& x : s) ci.push_back(Interval(root_ / "fixed", x));
  for (int smooth : {0, 1}) {
    for (int rough : {2, 3}) EXPECT_LT(ci[smooth][1], ci[rough][0]) << smooth << " " << rough;
  }
  // A quarter of the record has about a quarter of the degrees of freedom: each section's
  // interval (upper / lower) is wider than the whole road's.
  const Json whole = Json::parse(Slurp(root_ / "fixed" / "4-fit" / "fits.json"));
  const Json& w = whole["fits"][0]["A_ci95"];
  for (const auto& c : ci) EXPECT_GT(c[1] / c[0], w[1].get<double>() / w[0].get<double>());
  // A train longer than the road: the rule falls back to the lowest section, so none is restricted;
  // every section speed at the conservative end is at most that at the fitted A.
  const Json& p = j["sections"]["profiles"][0];
  double lowest = 1e9;
  for (const Json& x : s) {
    const Json& c = x["classes"][0];
    lowest = std::min(lowest, c["permissible"]["mph"].get<double>());
    EXPECT_LE(c["permissible"]["mph"].get<double>(), c["at_fitted_A"]["mph"].get<double>());
  }
  EXPECT_DOUBLE_EQ(p["line_speed"]["mph"].get<double>(), lowest);
}

TEST_F(Sections, WithoutSectionsTheTableIsTheWholeRoadsAlone) {
  const Json j = Process(root_ / "road", "", "whole");
  EXPECT_FALSE(j.contains("sections"));
  EXPECT_EQ(Slurp(root_ / "whole" / "speeds.csv").find("section"), std::string::npos);
  EXPECT_FALSE(fs::exists(root_ / "whole" / "sections"));
  EXPECT_EQ(Slurp(root_ / "whole" / "report.html").find("Speed profile along the road"), std::string::npos);
}

TEST_F(Sections, ASectionTooShortToFitIsAGapNotANumber) {
  const fs::path survey = Road("short", "\n[[section]]\nname = \"stub\"\nfrom_m = 100\nto_m = 101\n");
  const Json j = Process(survey, "", "short-run");
  const Json& s = j["sections"]["sections"][0];
  EXPECT_EQ(s["fit_verdict"], "not fitted");
  EXPECT_TRUE(s["classes"].empty());
  EXPECT_THAT(s["gap"].get<std::string>(), HasSubstr("not fitted"));
  EXPECT_FALSE(fs::exists(root_ / "short-run" / "sections" / "01-stub"));
}

TEST_F(Sections, BadSectionTablesAreOneLineNamingTheManifestLine) {
  struct Case {
    std::string extra, expected;
  };
  for (const Case& c : {Case{"[[section]]\nname = \"a\"\nfrom_m = 50\nto_m = 10\n", "section.to_m: expected to_m > from_m"},
                        Case{"[[section]]\nname = \"a\"\nfrom_m = 0\nto_m = 300\n[[section]]\nname = \"b\"\nfrom_m = 200\nto_m = 400\n",
                             "section.from_m: overlaps section \"a\""},
                        Case{"[[section]]\nname = \"a\"\nfrom_m = 700\nto_m = 900\n", "lies outside the record"},
                        Case{"[[section]]\nname = \"a\"\nfrom_m = 0\n", "section.to_m: expected this key"},
                        Case{"[[section]]\nname = \"a\"\nfrom = 0\nto_m = 1\n", "section.from: unknown key"}}) {
    const fs::path survey = Road("bad", c.extra);
    const auto r = Trackride("process " + survey.string() + " --out " + (root_ / "bad-out").string() + " --quiet");
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_THAT(r.out, HasSubstr(c.expected));
    EXPECT_THAT(r.out, HasSubstr("survey.toml:"));
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
    EXPECT_FALSE(fs::exists(root_ / "bad-out"));
  }
}

}  // namespace

namespace {

TEST(SectionOptions, BadValuesExitTwoNamingTheOption) {
  const std::string road = (std::filesystem::path(TRACKRIDE_SOURCE_DIR) / "samples" / "ellington-main-arterial").string();
  const std::string out = (std::filesystem::temp_directory_path() / "trackride_sections_bad_options").string();
  for (const auto& [args, option] : {std::pair{"--section-m -3", "--section-m"},
                                     {"--section-m 30 --section-overlap-m 40", "--section-overlap-m"},
                                     {"--section-overlap-m 5", "--section-overlap-m"},
                                     {"--section-train-m 0", "--section-train-m"}}) {
    const auto r = trackride::testing::Trackride("process " + road + " --out " + out + " " + args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.out;
    EXPECT_THAT(r.out, ::testing::HasSubstr(option));
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
    EXPECT_FALSE(std::filesystem::exists(out));
  }
}

}  // namespace
