// Every worked survey.toml of docs/formats.md is accepted by `trackride ingest`: each ```toml
// block is written as a survey folder with a data file of the columns it names (a smooth,
// plausible record in the units it declares), and ingested.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include "tests/common/trackride_run.h"

namespace trackride::testing {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

std::vector<std::string> TomlBlocks(const std::string& md) {
  std::vector<std::string> blocks;
  const std::string open = "```toml\n", close = "```";
  for (std::size_t at = md.find(open); at != std::string::npos; at = md.find(open, at)) {
    const std::size_t start = at + open.size(), end = md.find(close, start);
    blocks.push_back(md.substr(start, end - start));
    at = end;
  }
  return blocks;
}

std::string Key(const std::string& toml, const std::string& key) {
  std::smatch m;
  const std::regex re("\\n" + key + " = \"([^\"]*)\"");
  return std::regex_search(toml, m, re) ? m[1].str() : "";
}

struct Column {
  std::string name, units;
};
Column ColumnOf(const std::string& toml, const std::string& axis) {
  std::smatch m;
  const std::regex re("\\n" + axis + " = \\{ column = \"([^\"]*)\", units = \"([^\"]*)\" \\}");
  EXPECT_TRUE(std::regex_search(toml, m, re)) << axis << " in\n" << toml;
  return {m[1].str(), m[2].str()};
}

// A record of 800 rows: x every 0.25 m, 0.5 ft or 0.01 s; y a few tenths of its unit (within
// every plausibility limit of docs/formats.md).
void WriteRecord(const fs::path& file, const Column& x, const Column& y, const std::string& delimiter) {
  std::ofstream out(file);
  out << x.name << delimiter << y.name << '\n';
  const double step = x.units == "s" ? 0.01 : x.units == "ft" ? 0.5 : 0.25;
  for (int i = 0; i < 800; ++i) {
    out << i * step << delimiter << 0.2 * std::sin(0.37 * i) + 0.1 * std::sin(1.9 * i + 0.4) << '\n';
  }
}

TEST(FormatsDoc, EveryWorkedSurveyTomlIsAcceptedByIngest) {
  const std::string md = Slurp(fs::path(TRACKRIDE_SOURCE_DIR) / "docs" / "formats.md");
  const std::vector<std::string> blocks = TomlBlocks(md);
  ASSERT_GE(blocks.size(), 5u) << "a worked survey.toml per kind of channel";
  std::vector<std::string> instruments;
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    const std::string& toml = "\n" + blocks[b];
    const fs::path dir = fs::path(::testing::TempDir()) / ("formats_doc_" + std::to_string(b));
    fs::remove_all(dir);
    fs::create_directories(dir / "survey");
    std::ofstream(dir / "survey" / "survey.toml") << blocks[b];
    const std::string delimiter = Key(toml, "delimiter").empty() ? "," : Key(toml, "delimiter");
    WriteRecord(dir / "survey" / Key(toml, "file"), ColumnOf(toml, "x"), ColumnOf(toml, "y"), delimiter);
    const CommandRun r = Trackride("ingest " + (dir / "survey").string() + " --out " + (dir / "out").string());
    EXPECT_EQ(r.code, 0) << blocks[b] << r.out;
    EXPECT_THAT(r.out, HasSubstr("wrote 1 channel(s)")) << blocks[b];
    instruments.push_back(Key(toml, "instrument"));
  }
  for (const char* kind : {"tilt", "gradient", "axle_accelerometer", "mid_chord", "direct"}) {
    EXPECT_THAT(instruments, ::testing::Contains(kind)) << "no worked example for " << kind;
  }
}

}  // namespace
}  // namespace trackride::testing
