// `trackride fit` end to end on an invert-style folder written here: outputs, estimate marking,
// reproducible bytes, and exit code 2 with a message naming the option or band.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/channel_io.h"
#include "core/roughness.h"
#include "core/spectrum_io.h"
#include "tests/fit/synthetic.h"

namespace trackride::fit {
namespace {

namespace fs = std::filesystem;

std::string Slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct CommandRun {
  int code;
  std::string err;
};

CommandRun Trackride(const std::string& args, const fs::path& dir) {
  const fs::path err = dir / "stderr.txt";
  const std::string cmd = std::string(TRACKRIDE_BINARY) + " " + args + " > " + (dir / "stdout.txt").string() +
                          " 2> " + err.string();
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, Slurp(err)};
}

// An invert output folder with one cross-level track spectrum: a chart-sampled periodogram of
// A = 3e-8 m^2 (cycles/m)^1, n = 2 (N = 256, 0.36 m).
fs::path MakeInvertDir(const fs::path& root) {
  const fs::path dir = root / "invert";
  fs::create_directories(dir);
  const auto s = [](double om) { return 3e-8 / (om * om); };
  SpectrumArtefact a;
  a.survey = {.colliery = "Test", .road = "drift", .date = "1983-06-23", .gauge_m = 0.762};
  a.spectrum = testing::Periodogram(testing::GaussianRecord(s, 256, 0.36, 9), 0.36, Quantity::kCrossLevel);
  a.spectrum.name = "xl";
  a.channel.name = "xl";
  a.channel.quantity = Quantity::kCrossLevel;
  a.channel.instrument = Instrument::kDirect;
  a.channel.format = ChannelFormat::kChart;
  a.channel.source_axis = SourceAxis::kDistance;
  a.channel.spacing_m = 0.36;
  a.channel.segments.push_back({.start_m = 0, .values = std::vector<double>(256, 0.0)});
  const std::string item = WriteSpectrumArtefact(dir, a);
  WriteStageIndex(dir, {.stage = "invert", .survey = a.survey, .items = {item}, .provenance = Json::object()});
  return dir;
}

class FitCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("trackride_cmd_fit_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
    in_ = MakeInvertDir(root_);
  }
  void TearDown() override {
    if (std::getenv("TRACKRIDE_KEEP_TEST_DIRS") == nullptr) fs::remove_all(root_);
  }
  fs::path root_, in_;
};

TEST_F(FitCommand, WritesFitsWithAnEstimatedLateralEntryAndTheSameBytesTwice) {
  const CommandRun r = Trackride("fit " + in_.string() + " --out " + (root_ / "out").string() +
                              " --band-cpm 0.0108,1.38",
                          root_);
  ASSERT_EQ(r.code, 0) << r.err;
  const FitsArtefact a = ReadFitsArtefact(root_ / "out/fits.json");
  ASSERT_EQ(a.fits.size(), 2u);
  EXPECT_EQ(a.fits[0].quantity, Quantity::kCrossLevel);
  EXPECT_FALSE(a.fits[0].estimated);
  EXPECT_EQ(a.fits[0].bins, 127);
  EXPECT_EQ(a.fits[1].quantity, Quantity::kLateralAlignment);
  EXPECT_TRUE(a.fits[1].estimated);
  EXPECT_DOUBLE_EQ(a.fits[1].a, 100 * a.fits[0].a);
  EXPECT_EQ(ReadStageIndex(root_ / "out", "fit").items, std::vector<std::string>{"fits.json"});
  const std::string first = Slurp(root_ / "out/fits.json");
  EXPECT_EQ(first.find(root_.string()), std::string::npos);  // no absolute paths
  ASSERT_EQ(Trackride("fit " + in_.string() + " --out " + (root_ / "out").string() + " --band-cpm 0.0108,1.38",
                      root_).code, 0);
  EXPECT_EQ(Slurp(root_ / "out/fits.json"), first);
}

// The text output is for people: about 4 significant digits (counts such as bins and dof are
// whole numbers), the verdict, and the references in words; residuals.csv has a row per bin.
TEST_F(FitCommand, PrintsNumbersRoundedForPeopleAndWritesTheResiduals) {
  const CommandRun r = Trackride("fit " + in_.string() + " --out " + (root_ / "out").string(), root_);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string out = Slurp(root_ / "stdout.txt");
  EXPECT_NE(out.find("n = 2 (fixed); fit good"), std::string::npos) << out;
  EXPECT_NE(out.find(" x Mine track, cross-level, newly laid (thesis, n = 2)"), std::string::npos) << out;
  std::istringstream words(out);
  for (std::string w; words >> w;) {
    const auto start = w.find_first_of("0123456789");
    if (start == std::string::npos) continue;
    std::string number = w.substr(start, w.find_first_not_of("0123456789.e-", start) - start);
    if (number.find('.') == std::string::npos && number.find('e') == std::string::npos) continue;  // a count
    std::string mantissa = number.substr(0, number.find('e'));
    std::erase(mantissa, '.');
    mantissa.erase(0, mantissa.find_first_not_of('0'));
    EXPECT_LE(mantissa.size(), 4u) << number << " in: " << out;
  }
  const FitsArtefact a = ReadFitsArtefact(root_ / "out/fits.json");
  std::ifstream csv(root_ / "out/residuals.csv");
  std::string line;
  int rows = -1;  // the header
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, a.fits[0].bins);  // the lateral estimate has no bins of its own
}

TEST_F(FitCommand, ExitsTwoNamingTheOptionForAnExponentOutsideTwoToFour) {
  const CommandRun r = Trackride("fit " + in_.string() + " --out " + (root_ / "out").string() + " --n 5", root_);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--n"), std::string::npos) << r.err;
}

TEST_F(FitCommand, ExitsTwoNamingTheBandWhenItLiesOutsideTheSpectrum) {
  const CommandRun r = Trackride("fit " + in_.string() + " --out " + (root_ / "out").string() + " --band-cpm 0.05,3",
                          root_);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--band-cpm"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("outside"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(root_ / "out/fits.json"));
}

TEST_F(FitCommand, ExitsTwoNamingTheBandWhenItHoldsTooFewUnmaskedBins) {
  const CommandRun r = Trackride("fit " + in_.string() + " --out " + (root_ / "out").string() +
                              " --band-cpm 0.1,0.15 --min-bins 8",
                          root_);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--band-cpm"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("at least 8"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace trackride::fit
