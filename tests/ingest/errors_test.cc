// Every kind of bad input: exit code 2 and one line naming file, line, column or
// field, and what was expected; nothing written.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "ingest/ingest.h"
#include "survey_fixture.h"

namespace trackride::ingest {
namespace {

using testing::MakeSurvey;

const char* kChannel = R"([[channel]]
name = "cross-level"
file = "cl.csv"
quantity = "cross_level"
instrument = "tilt"
format = "chart"
x = { column = "distance", units = "m" }
y = { column = "roll", units = "deg" }
half_base_m = 1.25
)";

std::string GoodChart() {
  std::string csv = "distance,roll\n";
  for (int i = 0; i < 300; ++i) csv += std::to_string(0.3 * i) + "," + std::to_string(0.01 * (i % 17)) + "\n";
  return csv;
}

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

struct BadCase {
  std::string label;
  std::string manifest;  // the [[channel]] part
  std::string csv;       // contents of cl.csv
  std::string expected;  // the exact message, after the survey folder prefix
};

std::vector<BadCase> Cases() {
  const std::string ok = GoodChart();
  const std::string accel = Replace(Replace(Replace(Replace(kChannel, "\"cross_level\"", "\"vertical_profile\""),
                                                    "\"tilt\"", "\"axle_accelerometer\""),
                                            "\"deg\"", "\"g\""),
                                    "half_base_m = 1.25\n", "");
  const std::string by_time = Replace(Replace(kChannel, "\"m\" }", "\"s\" }"), "\"chart\"", "\"logged\"");
  return {
      {"malformed row", kChannel, ok + "1,2,3\n", "cl.csv:302: malformed row: expected 2 fields as in the header, found 3"},
      {"not a number", kChannel, ok + "91,0.1.2\n", "cl.csv:302:2: column \"roll\": expected a number, got \"0.1.2\""},
      {"missing column", Replace(kChannel, "\"roll\"", "\"tilt\""), ok,
       "cl.csv:1: column \"tilt\": expected this column in the header; the header has: distance, roll"},
      {"empty file", kChannel, "", "cl.csv: expected a CSV file with a header row, found an empty file"},
      {"header only", kChannel, "distance,roll\n", "cl.csv:1: expected at least one data row after the header"},
      {"non-finite value", kChannel, ok + "91,inf\n",
       "cl.csv:302:2: column \"roll\": expected a finite number or an empty field for a missing value, got \"inf\""},
      {"unknown unit", Replace(kChannel, "\"deg\"", "\"degrees\""), ok,
       "survey.toml:15:32: channel.y.units: unknown unit \"degrees\"; expected one of rad, mrad, deg"},
      {"unit of the wrong kind", Replace(kChannel, "\"deg\"", "\"mm\""), ok,
       "survey.toml:15:32: channel.y.units: \"mm\" is a unit of length; expected a unit of angle: rad, mrad, deg"},
      {"unknown quantity", Replace(kChannel, "\"cross_level\"", "\"twist\""), ok,
       "survey.toml:11:12: channel.quantity: unknown quantity \"twist\"; expected cross_level | vertical_profile | "
       "lateral_alignment | gauge"},
      {"unknown instrument", Replace(kChannel, "\"tilt\"", "\"laser\""), ok,
       "survey.toml:12:14: channel.instrument: unknown instrument \"laser\"; expected tilt | gradient | mid_chord | "
       "axle_accelerometer | direct"},
      {"instrument that cannot measure the quantity", Replace(kChannel, "\"tilt\"", "\"gradient\""), ok,
       "survey.toml:12:14: channel.instrument: a gradient instrument cannot measure cross_level; it measures "
       "vertical_profile"},
      {"time record without a speed", by_time, ok,
       "survey.toml:8:1: channel.speed_mph: expected this key: a record against time (x in s) needs the constant "
       "speed to turn time into distance"},
      {"accelerometer without a speed", accel, ok,
       "survey.toml:8:1: channel.speed_mph: expected this key: an axle accelerometer record needs the vehicle's "
       "speed (eq 3.19-3.20)"},
      {"non-increasing time axis", by_time + "speed_mph = 10\n", ok + "89.6,0.1\n",
       "cl.csv:302:1: column \"distance\": expected a strictly increasing time axis in a logged record"},
      {"duplicate channel names", std::string(kChannel) + "\n" + kChannel, ok,
       "survey.toml:19:8: channel.name: expected a unique channel name; \"cross-level\" is used twice"},
      {"path leaving the survey folder", Replace(kChannel, "\"cl.csv\"", "\"../cl.csv\""), ok,
       "survey.toml:10:8: channel.file: expected a file inside the survey folder, but \"../cl.csv\" resolves outside it"},
      {"absolute path", Replace(kChannel, "\"cl.csv\"", "\"/etc/passwd\""), ok,
       "survey.toml:10:8: channel.file: expected a path relative to survey.toml, got \"/etc/passwd\""},
      {"fewer points than a spectrum needs", kChannel, "distance,roll\n0,0\n1,0\n2,0.1\n",
       "cl.csv: min_points: expected at least 64 samples in a segment for a spectrum estimate; the longest has 3 "
       "at 1 m spacing"},
      {"a roll of 20 degrees", kChannel, ok + "91,20\n",
       "cl.csv:302:2: column \"roll\": expected a roll angle within 10 deg (no track has more), got 20 deg"},
      {"a gradient of 1 in 2",
       Replace(Replace(Replace(kChannel, "\"cross_level\"", "\"vertical_profile\""), "\"tilt\"", "\"gradient\""),
               "\"deg\"", "\"rad\""),
       ok + "91,0.4636\n",  // atan(1/2)
       "cl.csv:302:2: column \"roll\": expected a gradient no steeper than 1 in 3 (no track has more), got 0.4636 rad"},
      {"missing half base", Replace(kChannel, "half_base_m = 1.25\n", ""), ok,
       "survey.toml:8:1: channel.half_base_m: expected this key: a tilt record needs the half base b of the "
       "measuring vehicle (m)"},
      {"zero half base", Replace(kChannel, "1.25", "0"), ok,
       "survey.toml:16:15: channel.half_base_m: expected a half base b of the measuring vehicle in m in [0.001, 20], "
       "got 0"},
      {"misspelt key", Replace(kChannel, "half_base_m", "half_base"), ok,
       "survey.toml:16:1: channel.half_base: unknown key; did you mean \"half_base_m\"?"},
      {"missing data file", Replace(kChannel, "\"cl.csv\"", "\"nope.csv\""), ok,
       "nope.csv: expected a readable data file, found none"},
      {"bad TOML", std::string(kChannel) + "zz = = 1\n", ok, "survey.toml:17:6: expected valid TOML: Error while "
       "parsing value: could not determine value type"},
      {"missing chart value", kChannel, ok + "91,\n",
       "cl.csv:302:2: column \"roll\": expected a value: a digitised chart point needs both x and y (leave the point "
       "out instead)"},
      {"non-uniform log", Replace(kChannel, "\"chart\"", "\"logged\""), ok + "90.15,0\n",
       "cl.csv:302:1: column \"distance\": expected uniform samples: this step is 1.5 times the "
       "record's sample step (a whole number, within 0.1, is expected of a logged record; digitised points belong "
       "in format = \"chart\")"},
  };
}

TEST(IngestErrors, EveryBadInputNamesWhereAndWhatWasExpected) {
  int n = 0;
  for (const BadCase& c : Cases()) {
    const auto dir = MakeSurvey("bad" + std::to_string(n++), c.manifest, {{"cl.csv", c.csv}});
    try {
      IngestSurvey(dir, IngestOptions{});
      ADD_FAILURE() << c.label << ": no error";
    } catch (const InputError& e) {
      const std::string prefix = (dir / "").lexically_normal().string();
      std::string what = e.what();
      if (what.rfind(prefix, 0) == 0) what = what.substr(prefix.size());
      EXPECT_EQ(what, c.expected) << c.label;
    }
  }
}

TEST(IngestErrors, TheCommandExitsWithCode2AndOneLineAndWritesNothing) {
  const BadCase c = Cases()[1];
  const auto dir = MakeSurvey("cli_bad", c.manifest, {{"cl.csv", c.csv}});
  const auto out = testing::FreshDir("cli_bad_out");
  std::filesystem::remove_all(out);
  const auto err = out.string() + ".stderr";
  const std::string cmd = std::string(TRACKRIDE_BINARY) + " ingest " + dir.string() + " --out " + out.string() +
                          " 2> " + err;
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
  std::ifstream in(err);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), "trackride ingest: error: " + (dir / "cl.csv").string() + ":302:2: column \"roll\": " +
                            "expected a number, got \"0.1.2\"\n");
  EXPECT_FALSE(std::filesystem::exists(out));  // nothing written, not even the folder
}

TEST(IngestErrors, AnUnknownOptionIsAUsageError) {
  const std::string cmd = std::string(TRACKRIDE_BINARY) + " ingest --frobnicate 2>/dev/null";
  const int status = std::system(cmd.c_str());
  EXPECT_EQ(WEXITSTATUS(status), 1);
}

}  // namespace
}  // namespace trackride::ingest

namespace trackride::ingest {
namespace {

// Hand-made files go wrong in every way: whatever a corrupted file holds, ingest either
// reads it or throws InputError (exit 2); it never crashes, hangs or throws anything else.
TEST(IngestErrors, CorruptedFilesFailCleanly) {
  const std::string good = GoodChart();
  std::uint64_t state = 99;
  auto next = [&] { return state = state * 6364136223846793005ULL + 1442695040888963407ULL; };
  const std::string alphabet = "0123456789.,-+eE \t\r\n#\"NAinf\xEF\xBB\xBF\x00";
  int ok = 0, rejected = 0;
  for (int trial = 0; trial < 300; ++trial) {
    std::string text = good;
    const int edits = 1 + static_cast<int>(next() >> 60);
    for (int e = 0; e < edits; ++e) {
      const std::size_t at = (next() >> 20) % text.size();
      switch ((next() >> 40) % 3) {
        case 0: text[at] = alphabet[(next() >> 33) % alphabet.size()]; break;
        case 1: text.erase(at, 1 + (next() >> 50) % 40); break;
        default: text.insert(at, std::string(1 + (next() >> 58), alphabet[(next() >> 33) % alphabet.size()]));
      }
      if (text.empty()) text = "x";
    }
    const auto dir = MakeSurvey("corrupt", kChannel, {{"cl.csv", text}});
    try {
      IngestSurvey(dir, IngestOptions{});
      ++ok;
    } catch (const InputError&) {
      ++rejected;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "trial " << trial << ": not an InputError: " << e.what();
    }
  }
  // Both outcomes occur, so the corruption neither always breaks nor never touches the data.
  EXPECT_GT(rejected, 0);
  EXPECT_GT(ok, 0);
}

TEST(IngestErrors, RefusesToWriteIntoTheSurveyFolder) {
  const auto dir = MakeSurvey("self", kChannel, {{"cl.csv", GoodChart()}});
  const IngestResult r = IngestSurvey(dir, IngestOptions{});
  EXPECT_THROW(WriteIngestOutput(r, IngestOptions{}, dir / "."), InputError);
}

}  // namespace
}  // namespace trackride::ingest
