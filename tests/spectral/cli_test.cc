// `trackride psd` and `trackride invert` as a user runs them: exit codes and messages for bad
// input, and a folder-to-folder run (the built executable, TRACKRIDE_BINARY).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "core/channel_io.h"
#include "core/spectrum_io.h"
#include "test_util.h"

namespace trackride {
namespace {

namespace fs = std::filesystem;

struct CommandRun {
  int code = -1;
  std::string err;
};

CommandRun Trackride(const std::string& args, const fs::path& dir) {
  const fs::path err = dir / "stderr.txt";
  const std::string cmd = std::string(TRACKRIDE_BINARY) + " " + args + " >/dev/null 2>" + err.string();
  const int status = std::system(cmd.c_str());
  CommandRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(err);
  r.err.assign(std::istreambuf_iterator<char>(in), {});
  return r;
}

// An ingest-like folder with one channel.
fs::path IngestFolder(const std::string& name, Channel c, double gauge_m = 0.762) {
  const fs::path dir = fs::temp_directory_path() / ("trackride_cli_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir / "ingest");
  ChannelArtefact a;
  a.survey = {"Test", "road", "2026-01-01", gauge_m, ""};
  a.channel = std::move(c);
  a.provenance = ToJson(Provenance{.command = "test", .options = {}, .inputs = {}});
  const std::string stem = WriteChannelArtefact(dir / "ingest", a);
  WriteStageIndex(dir / "ingest", {.stage = "ingest", .survey = a.survey, .items = {stem + ".json"}, .provenance = {}});
  return dir;
}

Channel TiltChannel(std::size_t samples, double half_base_m = 1.25) {
  Channel c;
  c.name = "xl";
  c.quantity = Quantity::kCrossLevel;
  c.instrument = Instrument::kTilt;
  c.format = ChannelFormat::kLogged;
  c.source_axis = SourceAxis::kDistance;
  c.spacing_m = 0.1;
  c.half_base_m = half_base_m;
  c.segments.push_back({0.0, spectral::testing::GaussianNoise(samples, 3, 1e-3)});
  return c;
}

TEST(PsdCommand, WritesASpectrumPerChannelAndInvertReadsIt) {
  const fs::path dir = IngestFolder("ok", TiltChannel(3000));
  const std::string in = (dir / "ingest").string(), psd = (dir / "psd").string(), inv = (dir / "inv").string();
  ASSERT_EQ(Trackride("psd " + in + " --out " + psd, dir).code, 0);
  const StageIndex index = ReadStageIndex(psd, "psd");
  ASSERT_EQ(index.items.size(), 1u);
  const SpectrumArtefact a = ReadSpectrumArtefact(fs::path(psd) / index.items[0]);
  EXPECT_EQ(a.spectrum.value_unit, "rad");
  EXPECT_EQ(a.provenance["inputs"].size(), 2u);  // the channel's JSON and CSV, hashed
  ASSERT_EQ(Trackride("invert " + psd + " --out " + inv, dir).code, 0);
  const StageIndex index2 = ReadStageIndex(inv, "invert");
  const SpectrumArtefact t = ReadSpectrumArtefact(fs::path(inv) / index2.items[0]);
  EXPECT_EQ(t.spectrum.domain, SpectrumDomain::kTrack);
  ASSERT_EQ(t.extra_columns.size(), 3u);
  EXPECT_EQ(t.extra_columns[0].name, "measured_density");
  EXPECT_EQ(t.extra_columns[1].name, "response_sq");
  EXPECT_EQ(t.extra_columns[2].name, "mask_reason");
  // Same input, same bytes.
  const std::string inv2 = (dir / "inv2").string();
  ASSERT_EQ(Trackride("invert " + psd + " --out " + inv2, dir).code, 0);
  auto slurp = [](const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(f), {});
  };
  EXPECT_EQ(slurp(fs::path(inv) / index2.items[0]), slurp(fs::path(inv2) / index2.items[0]));
}

TEST(PsdCommand, BadOptionsAndRecordsExitTwoNamingTheOptionOrField) {
  const fs::path dir = IngestFolder("bad", TiltChannel(1000));  // 100 m
  const std::string in = (dir / "ingest").string(), out = (dir / "out").string();
  struct Bad {
    std::string args, needle;
  };
  for (const Bad& b : {Bad{"--overlap 1", "--overlap"}, Bad{"--overlap 1.5", "--overlap"},
                       Bad{"--segment-m 150", "--segment-m"}, Bad{"--segment-m 0", "--segment-m"},
                       Bad{"--segment-samples 2000", "--segment-samples"}, Bad{"--window kaiser", "--window"},
                       Bad{"--detrend cubic", "--detrend"}, Bad{"--confidence 1", "--confidence"}}) {
    const CommandRun r = Trackride("psd " + in + " --out " + out + " " + b.args, dir);
    EXPECT_EQ(r.code, 2) << b.args << ": " << r.err;
    EXPECT_NE(r.err.find(b.needle), std::string::npos) << r.err;
  }
  // A record too short for any spectrum.
  const fs::path tiny = IngestFolder("tiny", TiltChannel(5));
  CommandRun r = Trackride("psd " + (tiny / "ingest").string() + " --out " + out, tiny);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("channel xl"), std::string::npos) << r.err;
  // An instrument that cannot measure the channel's quantity.
  Channel wrong = TiltChannel(1000);
  wrong.quantity = Quantity::kVerticalProfile;
  const fs::path w = IngestFolder("wrong", wrong);
  r = Trackride("psd " + (w / "ingest").string() + " --out " + out, w);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("channel.instrument"), std::string::npos) << r.err;
}

TEST(InvertCommand, BadGeometryExitsTwoNamingTheField) {
  struct Bad {
    Channel channel;
    double gauge_m;
    std::string needle;
  };
  Channel accel = TiltChannel(2000);
  accel.instrument = Instrument::kAxleAccelerometer;
  accel.quantity = Quantity::kVerticalProfile;
  accel.half_base_m.reset();
  accel.speed_mps = 0.0;
  Channel neg = accel;
  neg.speed_mps = -2.0;
  int i = 0;
  for (const Bad& b : {Bad{TiltChannel(2000, 0.0), 0.762, "channel.half_base_m"},
                       Bad{TiltChannel(2000, -1.0), 0.762, "channel.half_base_m"},
                       Bad{TiltChannel(2000), 0.0, "survey.gauge_m"}, Bad{accel, 0.762, "channel.speed_mps"},
                       Bad{neg, 0.762, "channel.speed_mps"}}) {
    // Refused where the channel is first read back (psd), not carried on to invert.
    const fs::path dir = IngestFolder("geom" + std::to_string(i++), b.channel, b.gauge_m);
    const CommandRun r = Trackride("psd " + (dir / "ingest").string() + " --out " + (dir / "psd").string(), dir);
    EXPECT_EQ(r.code, 2) << b.needle << ": " << r.err;
    EXPECT_NE(r.err.find(b.needle), std::string::npos) << r.err;
  }
  const fs::path dir = IngestFolder("wl", TiltChannel(2000));
  const std::string psd = (dir / "psd").string();
  ASSERT_EQ(Trackride("psd " + (dir / "ingest").string() + " --out " + psd, dir).code, 0);
  const CommandRun r = Trackride("invert " + psd + " --out " + (dir / "inv").string() + " --water-level 1", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--water-level"), std::string::npos) << r.err;
}

// A bad item costs only itself: the others are written, the index lists only them, and the
// exit code is 3 (README, exit codes); with every item bad it is 2.
TEST(PsdCommand, APartialBatchWritesTheGoodItemsAndExitsThree) {
  const fs::path dir = fs::temp_directory_path() / ("trackride_cli_partial_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "ingest");
  const SurveyInfo survey{"Test", "road", "2026-01-01", 0.762, ""};
  std::vector<std::string> items;
  for (const auto& [name, samples] : {std::pair<std::string, std::size_t>{"good", 3000}, {"short", 5}}) {
    ChannelArtefact a;
    a.survey = survey;
    a.channel = TiltChannel(samples);
    a.channel.name = name;
    a.provenance = ToJson(Provenance{.command = "test", .options = {}, .inputs = {}});
    items.push_back(WriteChannelArtefact(dir / "ingest", a) + ".json");
  }
  WriteStageIndex(dir / "ingest", {.stage = "ingest", .survey = survey, .items = items, .provenance = {}});
  const std::string psd = (dir / "psd").string();
  const CommandRun r = Trackride("psd " + (dir / "ingest").string() + " --out " + psd, dir);
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("channel short"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("1 of 2 channels failed"), std::string::npos) << r.err;
  const StageIndex index = ReadStageIndex(psd, "psd");
  ASSERT_EQ(index.items.size(), 1u);
  EXPECT_EQ(index.items[0], "good.psd.json");
  // The index's provenance names the good channel's JSON and data file, not the failed one's.
  ASSERT_EQ(index.provenance["inputs"].size(), 2u);
  EXPECT_EQ(index.provenance["inputs"][0]["path"], "good.json");
  EXPECT_EQ(index.provenance["inputs"][1]["path"], "good.h5");

  // invert: one spectrum readable, one whose JSON is damaged.
  fs::copy_file(fs::path(psd) / "good.psd.json", fs::path(psd) / "copy.psd.json");
  { std::ofstream(fs::path(psd) / "copy.psd.json") << "{ not json"; }
  const std::string write_id = ReadStageIndex(psd, "psd").write_id;  // the index stays of the folder's write
  WriteStageIndex(psd, {.stage = "psd", .survey = survey, .items = {"good.psd.json", "copy.psd.json"}, .provenance = {},
                        .write_id = write_id});
  const std::string inv = (dir / "inv").string();
  const CommandRun r2 = Trackride("invert " + psd + " --out " + inv, dir);
  EXPECT_EQ(r2.code, 3) << r2.err;
  EXPECT_NE(r2.err.find("copy.psd.json"), std::string::npos) << r2.err;
  EXPECT_NE(r2.err.find("1 of 2 spectra failed"), std::string::npos) << r2.err;
  EXPECT_EQ(ReadStageIndex(inv, "invert").items.size(), 1u);

  // Every item bad: exit 2, nothing listed as written.
  WriteStageIndex(psd, {.stage = "psd", .survey = survey, .items = {"copy.psd.json"}, .provenance = {},
                        .write_id = write_id});
  const std::string inv3 = (dir / "inv3").string();
  const CommandRun r3 = Trackride("invert " + psd + " --out " + inv3, dir);
  EXPECT_EQ(r3.code, 2) << r3.err;
  EXPECT_FALSE(fs::exists(fs::path(inv3) / "index.json"));
}

}  // namespace
}  // namespace trackride
