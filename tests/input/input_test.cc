// Bad input as a hostile tester gives it, to the built trackride: every case exits 2 with one
// line naming the file, the line or field, and what was expected; never exit 0 with garbage,
// never exit 4, and no control character from an input reaches the terminal raw.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "core/artefact.h"
#include "tests/folders/folders.h"

namespace trackride::input {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using folders::FreshDir;
using folders::ReadAll;
using folders::Result;
using folders::WriteText;
using ordered_json = nlohmann::ordered_json;
namespace fs = std::filesystem;

// trackride with `args`, its stderr kept in `dir`.
Result Launch(const fs::path& dir, std::vector<std::string> args) {
  return folders::Trackride({.args = std::move(args)}, dir);
}

// The rule every bad input follows: exit 2, one line of text (no control character but its
// newline), naming each of `needles`.
void ExpectOneLineExitTwo(const Result& r, const std::vector<std::string>& needles) {
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(std::any_of(r.err.begin(), r.err.end() - (r.err.empty() ? 0 : 1),
                           [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; }))
      << r.err;
  for (const std::string& n : needles) EXPECT_THAT(r.err, HasSubstr(n));
}

const char* kSurvey =
    "[survey]\ncolliery = \"Test\"\nroad = \"Test road\"\ndate = 1983-10-04\ngauge_m = 0.762\n\n";

// One logged channel measured directly in mm against distance in m; `extra` is appended to
// its [[channel]] table.
std::string LoggedChannel(const std::string& extra = "", const std::string& file = "p.csv") {
  return "[[channel]]\nname = \"p\"\nfile = \"" + file +
         "\"\nquantity = \"vertical_profile\"\ninstrument = \"direct\"\nformat = \"logged\"\n"
         "x = { column = \"distance\", units = \"m\" }\ny = { column = \"z\", units = \"mm\" }\n" + extra;
}

// 200 rows 0.1 m apart, then `tail` rows.
std::string LoggedCsv(const std::string& tail = "") {
  std::string csv = "distance,z\n";
  for (int i = 0; i < 200; ++i) csv += std::to_string(0.1 * i) + "," + std::to_string((i * 7919) % 13 - 6) + "\n";
  return csv + tail;
}

class BadInput : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = FreshDir(::testing::UnitTest::GetInstance()->current_test_info()->name()); }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  // A survey folder `name` holding survey.toml = kSurvey + `channels` and `files`.
  fs::path Survey(const std::string& name, const std::string& channels,
                  const std::map<std::string, std::string>& files) {
    const fs::path s = dir_ / name;
    fs::create_directories(s);
    WriteText(s / "survey.toml", std::string(kSurvey) + channels);
    for (const auto& [f, text] : files) WriteText(s / f, text);
    return s;
  }
  Result Ingest(const fs::path& survey, std::vector<std::string> more = {}) {
    std::vector<std::string> args{"ingest", survey.string(), "--out", (dir_ / "out").string()};
    args.insert(args.end(), more.begin(), more.end());
    return Launch(dir_, args);
  }
  // A good ingest folder of a logged channel and its psd folder, to be spoilt: their data files
  // as CSV, which a test edits as text.
  fs::path GoodIngest() {
    const fs::path s = Survey("good", LoggedChannel(), {{"p.csv", LoggedCsv()}});
    const fs::path out = dir_ / "ingested";
    const Result r = Launch(dir_, {"ingest", s.string(), "--out", out.string(), "--csv"});
    EXPECT_EQ(r.code, 0) << r.err;
    return out;
  }
  fs::path GoodPsd() {
    const fs::path in = GoodIngest(), out = dir_ / "psd";
    const Result r =
        Launch(dir_, {"psd", in.string(), "--out", out.string(), "--segment-m", "5", "--csv"});
    EXPECT_EQ(r.code, 0) << r.err;
    return out;
  }
  // A copy of folder `from` named `name` with the JSON `file` changed by `spoil`.
  fs::path Spoilt(const fs::path& from, const std::string& name, const std::string& file,
                  const std::function<void(ordered_json&)>& spoil) {
    const fs::path c = dir_ / name;
    fs::remove_all(c);
    fs::copy(from, c);
    ordered_json j = ordered_json::parse(ReadAll(c / file));
    spoil(j);
    WriteText(c / file, j.dump(2) + "\n");
    return c;
  }
  // Replaces `csv_name` in `folder` by `csv` and records its SHA-256 in `json_name`, as a
  // consistent forgery would: the reader must refuse what the CSV holds, not its hash.
  static void Forge(const fs::path& folder, const std::string& json_name, const std::string& csv_name,
                    const std::string& csv) {
    WriteText(folder / csv_name, csv);
    ordered_json j = ordered_json::parse(ReadAll(folder / json_name));
    j["csv_sha256"] = Sha256Hex(csv);
    WriteText(folder / json_name, j.dump(2) + "\n");
  }
  fs::path dir_;
};

TEST_F(BadInput, ALoggedDistanceJumpingTo1e18IsRefusedAtItsLine) {
  const fs::path s = Survey("jump", LoggedChannel(), {{"p.csv", LoggedCsv("1e18,0\n")}});
  ExpectOneLineExitTwo(Ingest(s), {"p.csv:202:1", "column \"distance\"", "within 1000 km"});
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

TEST_F(BadInput, AnIntegerBeyondTwoToThe53IsRefusedNotDereferenced) {
  const auto csv = std::map<std::string, std::string>{{"p.csv", LoggedCsv()}};
  for (const char* v : {"100000000000000000", "9223372036854775807", "-9223372036854775808"}) {
    SCOPED_TRACE(v);
    const std::string by_time =
        "[[channel]]\nname = \"p\"\nfile = \"p.csv\"\nquantity = \"vertical_profile\"\ninstrument = \"direct\"\n"
        "format = \"logged\"\nx = { column = \"distance\", units = \"s\" }\ny = { column = \"z\", units = \"mm\" }\n"
        "speed_mph = " + std::string(v) + "\n";
    ExpectOneLineExitTwo(Ingest(Survey("speed", by_time, csv)), {"survey.toml:15:13", "channel.speed_mph",
                                                                  "expected a manriding speed in mph in"});
  }
  const std::string tilt =
      "[[channel]]\nname = \"c\"\nfile = \"p.csv\"\nquantity = \"cross_level\"\ninstrument = \"tilt\"\n"
      "format = \"chart\"\nx = { column = \"distance\", units = \"m\" }\ny = { column = \"z\", units = \"mrad\" }\n"
      "half_base_m = -9007199254740993\n";
  ExpectOneLineExitTwo(Ingest(Survey("half", tilt, csv)), {"channel.half_base_m", "-9007199254740993"});
  // The synth spec, read by its own reader.
  WriteText(dir_ / "spec.toml", folders::SynthSpec(1, 100, 1) + "half_base_m = -9007199254740993\n");
  ExpectOneLineExitTwo(Launch(dir_, {"synth", (dir_ / "spec.toml").string(), "--out", (dir_ / "s").string()}),
                       {"spec.toml:", "channel[1].half_base_m", "expected a number within +-2^53"});
}

TEST_F(BadInput, AHugeSparseDataFileIsRefusedWithoutExhaustingMemory) {
  const fs::path s = Survey("sparse", LoggedChannel(), {{"p.csv", LoggedCsv()}});
  // 64 GiB of holes after the rows: its size says nothing of its rows.
  ASSERT_EQ(::truncate((s / "p.csv").c_str(), off_t{1} << 36), 0);
  ExpectOneLineExitTwo(Ingest(s), {"p.csv:202", "expected lines shorter than 16 MiB"});
}

TEST_F(BadInput, AnAbsurdReadingIsRefusedAtReadTimeEvenWithoutTheMagnitudeCheck) {
  const std::string accel =
      "[[channel]]\nname = \"a\"\nfile = \"p.csv\"\nquantity = \"vertical_profile\"\n"
      "instrument = \"axle_accelerometer\"\nformat = \"logged\"\nx = { column = \"distance\", units = \"s\" }\n"
      "y = { column = \"z\", units = \"g\" }\nspeed_mph = 10\n";
  const fs::path s = Survey("big", accel, {{"p.csv", LoggedCsv("20,1e308\n")}});
  ExpectOneLineExitTwo(Ingest(s, {"--no-magnitude-check"}), {"p.csv:202:2", "column \"z\"", "within 1e+06 m/s2"});
}

TEST_F(BadInput, ChannelArtefactNumbersAreCheckedWhenRead) {
  const fs::path in = GoodIngest();
  const auto psd = [&](const fs::path& folder) {
    return Launch(dir_, {"psd", folder.string(), "--out", (dir_ / "psd_out").string(), "--segment-m", "5"});
  };
  for (const double spacing : {5e-324, 0.0, -1.0, 1e300}) {
    SCOPED_TRACE(spacing);
    ExpectOneLineExitTwo(psd(Spoilt(in, "spacing", "p.json", [&](ordered_json& j) { j["channel"]["spacing_m"] = spacing; })),
                         {"p.json", "channel.spacing_m: expected a grid spacing in m in [1e-05, 100]"});
  }
  ExpectOneLineExitTwo(psd(Spoilt(in, "gauge", "p.json", [](ordered_json& j) { j["survey"]["gauge_m"] = 1e300; })),
                       {"p.json", "survey.gauge_m"});
  // A value of 1e308 in the CSV (its hash is checked last, after what is wrong in it).
  const fs::path c = dir_ / "value";
  fs::copy(in, c);
  std::string csv = ReadAll(c / "p.csv");
  const auto second = csv.find('\n', csv.find('\n') + 1);
  csv.insert(csv.find(',', second) + 1, "1e308");
  csv.erase(csv.find(',', second) + 6, csv.find(',', csv.find(',', second) + 1) - csv.find(',', second) - 6);
  Forge(c, "p.json", "p.csv", csv);
  ExpectOneLineExitTwo(psd(c), {"p.csv:3:2", "expected a value within 1e+06"});
}

TEST_F(BadInput, InvertRefusesASpectrumNoPsdCouldHaveWritten) {
  const fs::path psd = GoodPsd();
  const auto invert = [&](const fs::path& folder) {
    return Launch(dir_, {"invert", folder.string(), "--out", (dir_ / "inv").string()});
  };
  // The measured density at the first unmasked bin: negative, then zero.
  for (const char* density : {"-1e-9", "0"}) {
    SCOPED_TRACE(density);
    const fs::path c = dir_ / "density";
    fs::remove_all(c);
    fs::copy(psd, c);
    std::string csv = ReadAll(c / "p.psd.csv");
    // Rows: frequency,density,dof,lower,upper,masked; line 2 is bin 0 (masked), line 3 is used.
    std::size_t at = csv.find('\n', csv.find('\n') + 1) + 1;
    at = csv.find(',', at) + 1;
    csv.replace(at, csv.find(',', at) - at, density);
    Forge(c, "p.psd.json", "p.psd.csv", csv);
    ExpectOneLineExitTwo(invert(c), {"p.psd.csv:3:2", "density: expected a density > 0"});
  }
  for (const double level : {2.0, 0.0, 1.0, -0.5}) {
    SCOPED_TRACE(level);
    ExpectOneLineExitTwo(
        invert(Spoilt(psd, "level", "p.psd.json", [&](ordered_json& j) { j["spectrum"]["confidence_level"] = level; })),
        {"p.psd.json", "spectrum.confidence_level"});
  }
  ExpectOneLineExitTwo(invert(Spoilt(psd, "version", "p.psd.json", [](ordered_json& j) { j["format_version"] = 99; })),
                       {"p.psd.json", "format_version: expected"});
  ExpectOneLineExitTwo(
      invert(Spoilt(psd, "spacing", "p.psd.json", [](ordered_json& j) { j["channel"]["spacing_m"] = 0; })),
      {"p.psd.json", "channel.spacing_m"});
}

TEST_F(BadInput, AFileNameWithANulOrControlCharactersIsRefusedAndPrintedEscaped) {
  const auto csv = std::map<std::string, std::string>{{"p.csv", LoggedCsv()}};
  ExpectOneLineExitTwo(Ingest(Survey("nul", LoggedChannel("", "p.csv\\u0000../../../../etc/passwd"), csv)),
                       {"channel.file", "p.csv\\x00../../../../etc/passwd", "without NUL or control characters"});
  ExpectOneLineExitTwo(Ingest(Survey("newline", LoggedChannel("", "p\\n.csv"), csv)),
                       {"channel.file", "p\\n.csv"});
}

TEST_F(BadInput, ControlCharactersInNamesAndHeadersAreEscapedAndMessagesStayOneLine) {
  const auto csv = std::map<std::string, std::string>{{"p.csv", LoggedCsv()}};
  std::string manifest = std::string(kSurvey) + LoggedChannel();
  manifest.replace(manifest.find("\"Test\""), 6, "\"Te\\u001b[31mst\\r\"");
  const fs::path s = dir_ / "esc";
  fs::create_directories(s);
  WriteText(s / "survey.toml", manifest);
  WriteText(s / "p.csv", LoggedCsv());
  ExpectOneLineExitTwo(Ingest(s), {"survey.colliery", "Te\\x1b[31mst\\r", "without control characters"});
  // A header naming columns with an escape sequence and a carriage return inside it.
  std::string header_csv = LoggedCsv();
  header_csv.replace(0, 10, "dist\x1b[2Jance,\rz");
  ExpectOneLineExitTwo(Ingest(Survey("header", LoggedChannel(), {{"p.csv", header_csv}})),
                       {"p.csv:1", "dist\\x1b[2Jance, \\rz"});
}

TEST_F(BadInput, AFileNameTooLongOrALinkLoopIsSaidSo) {
  const auto csv = std::map<std::string, std::string>{{"p.csv", LoggedCsv()}};
  ExpectOneLineExitTwo(Ingest(Survey("long", LoggedChannel("", std::string(5000, 'a') + ".csv"), csv)),
                       {"channel.file", "at most 255 bytes"});
  const fs::path s = Survey("loop", LoggedChannel("", "loop.csv"), csv);
  fs::create_symlink("loop.csv", s / "loop.csv");
  ExpectOneLineExitTwo(Ingest(s), {"channel.file", "a loop of symbolic links"});
  const fs::path out = Survey("outside", LoggedChannel("", "out.csv"), csv);
  fs::create_symlink("/etc/passwd", out / "out.csv");
  ExpectOneLineExitTwo(Ingest(out), {"channel.file", "resolves outside it"});
}

TEST_F(BadInput, AHeaderSeparatedBySemicolonsOrTabsNamesTheDelimiterKey) {
  std::string semi = LoggedCsv(), tab = LoggedCsv();
  std::replace(semi.begin(), semi.end(), ',', ';');
  std::replace(tab.begin(), tab.end(), ',', '\t');
  ExpectOneLineExitTwo(Ingest(Survey("semi", LoggedChannel(), {{"p.csv", semi}})),
                       {"p.csv:1", "contains \";\"", "set delimiter = \";\""});
  ExpectOneLineExitTwo(Ingest(Survey("tab", LoggedChannel(), {{"p.csv", tab}})),
                       {"p.csv:1", "contains a tab", "set delimiter = \"\\t\""});
  // With the key set, the same files are read.
  EXPECT_EQ(Ingest(Survey("semi_ok", LoggedChannel("delimiter = \";\"\n"), {{"p.csv", semi}})).code, 0);
}

TEST_F(BadInput, UnknownKeysQuantitiesAndUnitsGetDidYouMean) {
  const auto csv = std::map<std::string, std::string>{{"p.csv", LoggedCsv()}};
  std::string quantity = LoggedChannel();
  quantity.replace(quantity.find("vertical_profile"), 16, "vertical-profile");
  ExpectOneLineExitTwo(Ingest(Survey("q", quantity, csv)),
                       {"channel.quantity", "did you mean \"vertical_profile\"?"});
  std::string unit = LoggedChannel();
  unit.replace(unit.find("\"mm\""), 4, "\"mmm\"");
  ExpectOneLineExitTwo(Ingest(Survey("u", unit, csv)), {"channel.y.units", "did you mean \"mm\"?"});
  ExpectOneLineExitTwo(Ingest(Survey("k", LoggedChannel("spacing = 0.1\n"), csv)),
                       {"survey.toml:15:1", "channel.spacing", "did you mean \"spacing_m\"?"});
  std::string instrument = LoggedChannel();
  instrument.replace(instrument.find("\"direct\""), 8, "\"drect\"");
  ExpectOneLineExitTwo(Ingest(Survey("i", instrument, csv)), {"channel.instrument", "did you mean \"direct\"?"});
  // A vehicle file, and a catalogue name.
  WriteText(dir_ / "v.toml", "[vehicle]\nname = \"v\"\nplane = \"vertical\"\n[[body]]\nname = \"car\"\nmas_kg = 1000\n");
  ExpectOneLineExitTwo(Launch(dir_, {"modes", (dir_ / "v.toml").string()}), {"v.toml:6", "did you mean \"mass_kg\"?"});
  ExpectOneLineExitTwo(Launch(dir_, {"modes", "two_axel_car"}), {"did you mean \"two_axle_car\"?"});
}

// A vertical vehicle with one body on one wheel, `body` and `element` appended to its tables.
std::string Vehicle(const std::string& body, const std::string& element = "", int bodies = 1) {
  std::string v = "[vehicle]\nname = \"v\"\nplane = \"vertical\"\n";
  for (int b = 0; b < bodies; ++b) {
    v += "[[body]]\nname = \"car" + std::to_string(b) + "\"\n" + (b == 0 ? body : "mass_kg = 1000\n");
  }
  v += "[[input]]\nname = \"wheel\"\ndistance_m = 0\n";
  for (int b = 0; b < bodies; ++b) {
    v += "[[element]]\nname = \"spring" + std::to_string(b) + "\"\nfrom = \"car" + std::to_string(b) +
         "\"\nto = \"wheel\"\nstiffness = 1e6\ndamping = 1e4\n" + (b == 0 ? element : "");
  }
  return v + "[[output]]\nname = \"o\"\nbody = \"car0\"\n";
}

TEST_F(BadInput, VehicleParametersOutsidePhysicalRangesAreRefused) {
  const auto modes = [&](const std::string& text) {
    WriteText(dir_ / "v.toml", text);
    return Launch(dir_, {"modes", (dir_ / "v.toml").string()});
  };
  ExpectOneLineExitTwo(modes(Vehicle("mass_kg = 1e300\n")), {"v.toml:6", "body car0.mass_kg", "got 1e+300",
                                                             "expected a mass in kg in [0.01, 1e+06]"});
  ExpectOneLineExitTwo(modes(Vehicle("mass_kg = 1000\n", "from_x_m = 1e300\n")),
                       {"element spring0.from_x_m", "expected a position on the body in m"});
  ExpectOneLineExitTwo(modes(Vehicle("mass_kg = 1000\n", "stiffness = -5\n")), {"v.toml"});
  ExpectOneLineExitTwo(modes(Vehicle("mass_kg = 1000\n pitch_inertia_kgm2 = 1e30\n")),
                       {"body car0.pitch_inertia_kgm2", "expected an inertia"});
  // Each value in range, but a spring of 1e-20 N/m under 1000 kg: the eigen-solution's residual
  // is far above round-off, so its modes are refused, not printed.
  ExpectOneLineExitTwo(modes(Vehicle("mass_kg = 1000\n", "").replace(
                           Vehicle("mass_kg = 1000\n", "").find("stiffness = 1e6"), 15, "stiffness = 1e-20")),
                       {"vehicle v", "cannot be trusted", "residual"});
  // 51 bodies: refused at once, not solved for minutes.
  ExpectOneLineExitTwo(modes(Vehicle("mass_kg = 1000\n", "", 51)), {"v.toml", "body: expected at most 50"});
}

TEST_F(BadInput, AnAbsurdPowerLawOrStepIsRefusedNamingTheOptionAsTyped) {
  for (const char* input : {"vertical_profile:1e308:4", "vertical_profile:1e-300:4", "vertical_profile:5e-8:1e9"}) {
    SCOPED_TRACE(input);
    ExpectOneLineExitTwo(Launch(dir_, {"respond", "two_axle_car", "--speed-mph", "10", "--input", input}), {"--input"});
  }
  ExpectOneLineExitTwo(Launch(dir_, {"respond", "two_axle_car", "--speed-mph", "10", "--input", "vertical_profil:5e-8:4"}),
                       {"--input", "did you mean \"vertical_profile\"?"});
  const Result r = Launch(dir_, {"respond", "two_axle_car", "--speed-mph", "10", "--step-rail-mm", "1e308"});
  ExpectOneLineExitTwo(r, {"--step-rail-mm", "at most 1000 mm"});
  EXPECT_THAT(r.err, Not(HasSubstr("--step-m")));
}

}  // namespace
}  // namespace trackride::input
