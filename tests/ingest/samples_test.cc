// End to end: `trackride ingest` reads every bundled sample survey and writes its channels.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include "core/channel_io.h"
#include "survey_fixture.h"

namespace trackride {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> SampleSurveys() {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(fs::path(TRACKRIDE_SOURCE_DIR) / "samples")) {
    if (fs::is_regular_file(e.path() / "survey.toml")) out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(Samples, EverySampleSurveyIngests) {
  const auto surveys = SampleSurveys();
  ASSERT_GE(surveys.size(), 3u) << "samples/ should hold at least three survey runs";
  for (const fs::path& s : surveys) {
    const fs::path out = ingest::testing::FreshDir("sample_" + s.filename().string());
    const std::string cmd = std::string(TRACKRIDE_BINARY) + " ingest " + s.string() + " --out " + out.string() +
                            " > " + out.string() + ".stdout.txt";  // beside: the folder is replaced whole
    const int status = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(status));
    ASSERT_EQ(WEXITSTATUS(status), 0) << s;
    const StageIndex index = ReadStageIndex(out, "ingest");
    EXPECT_FALSE(index.items.empty()) << s;
    for (const std::string& item : index.items) {
      const ChannelArtefact a = ReadChannelArtefact(out / item);
      EXPECT_GE(a.channel.total_samples(), 64u) << item;
      EXPECT_EQ(a.provenance["inputs"][1]["sha256"].get<std::string>().size(), 64u);
    }
  }
}

// Same inputs, same outputs, byte for byte.
TEST(Samples, IngestIsReproducibleByteForByte) {
  const auto surveys = SampleSurveys();
  ASSERT_FALSE(surveys.empty());
  const fs::path s = surveys.front();
  const fs::path a = ingest::testing::FreshDir("repro_a"), b = ingest::testing::FreshDir("repro_b");
  for (const fs::path& out : {a, b}) {
    const std::string cmd = std::string(TRACKRIDE_BINARY) + " ingest " + s.string() + " --out " + out.string() +
                            " > /dev/null";
    ASSERT_EQ(std::system(cmd.c_str()), 0);
  }
  int files = 0;
  for (const auto& e : fs::directory_iterator(a)) {
    std::ifstream fa(e.path(), std::ios::binary), fb(b / e.path().filename(), std::ios::binary);
    const std::string ta((std::istreambuf_iterator<char>(fa)), {}), tb((std::istreambuf_iterator<char>(fb)), {});
    EXPECT_EQ(ta, tb) << e.path().filename();
    ++files;
  }
  EXPECT_GT(files, 1);
}

}  // namespace
}  // namespace trackride
