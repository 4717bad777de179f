// kill -9 at seeded moments across a write (a test-only delay after each file and commit step,
// TRACKRIDE_TEST_WRITE_DELAY_MS, makes the kills land mid-write), each followed by a rerun:
// the target is always the complete old or the complete new folder, and after the rerun it is
// the new one with nothing left beside it.
#include <chrono>
#include <iostream>
#include <random>
#include <thread>

#include "core/output_folder.h"
#include "folders.h"

namespace trackride::folders {
namespace {

struct KillCounts {
  int kills = 0;
  int left_old = 0;     // the target was the complete old folder
  int left_new = 0;     // ... the complete new one
  int restored = 0;     // two-rename swap killed between its renames: the next writer put the old one back
  int left_litter = 0;  // temporaries beside the target after the kill (removed by the rerun)
};

std::vector<std::string> With(std::vector<std::string> args, const fs::path& out) {
  args.push_back("--out");
  args.push_back(out.string());
  return args;
}

// Alternates between the two commands writing `out`: each write killed at a seeded moment of
// its run, then run again to the end. With `two_renames`, every other write takes the swap of
// file systems without an atomic exchange.
KillCounts KillAndRerun(const std::array<std::vector<std::string>, 2>& commands, const fs::path& scratch,
                        int kills, unsigned seed, bool two_renames) {
  std::array<Snapshot, 2> refs;
  for (int i = 0; i < 2; ++i) {
    const fs::path ref = scratch / ("ref" + std::to_string(i));
    const Result r = Trackride({.args = With(commands[i], ref)}, scratch);
    EXPECT_EQ(r.code, 0) << r.err;
    refs[i] = *SnapshotOf(ref);
  }
  EXPECT_NE(refs[0], refs[1]);
  // How long a slowed write takes when it replaces a folder, as every write below does.
  const std::string delay = "TRACKRIDE_TEST_WRITE_DELAY_MS=8";
  EXPECT_EQ(Trackride({.args = With(commands[0], scratch / "probe"), .env = {delay}}, scratch).code, 0);
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(Trackride({.args = With(commands[1], scratch / "probe"), .env = {delay}}, scratch).code, 0);
  const double run_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  const fs::path out = scratch / "out";
  EXPECT_EQ(Trackride({.args = With(commands[0], out)}, scratch).code, 0);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> moment(0, 1.05 * run_s);
  KillCounts n;
  int current = 0;
  for (int k = 0; k < kills; ++k) {
    const int next = 1 - current;
    std::vector<std::string> env{delay};
    const bool renames = two_renames && k % 2 == 1;
    if (renames) env.push_back("TRACKRIDE_TEST_SWAP=rename");
    const pid_t pid = Spawn({.args = With(commands[next], out), .env = env, .err = scratch / "killed.txt"});
    std::this_thread::sleep_for(std::chrono::duration<double>(moment(rng)));
    ::kill(pid, SIGKILL);
    Wait(pid);
    ++n.kills;
    if (!Temporaries(out).empty()) ++n.left_litter;
    std::optional<Snapshot> now = SnapshotOf(out);
    if (!now) {
      // Only the two-rename swap has an instant without a target; the next writer restores it.
      EXPECT_TRUE(renames) << "kill " << k << " left no folder at the target";
      { OutputFolder next_writer(out, {}); }
      now = SnapshotOf(out);
      ++n.restored;
    }
    const bool is_old = now && *now == refs[current], is_new = now && *now == refs[next];
    EXPECT_TRUE(is_old || is_new) << "kill " << k << ": the target is neither the old nor the new folder";
    n.left_old += is_old ? 1 : 0;
    n.left_new += is_new ? 1 : 0;

    env.erase(env.begin());  // the rerun at full speed, with the same swap
    const Result r = Trackride({.args = With(commands[next], out), .env = env}, scratch);
    EXPECT_EQ(r.code, 0) << "rerun after kill " << k << ": " << r.err;
    EXPECT_EQ(SnapshotOf(out), refs[next]) << "rerun after kill " << k;
    EXPECT_EQ(Temporaries(out), std::vector<std::string>{}) << "rerun after kill " << k;
    current = next;
  }
  return n;
}

void Report(const std::string& what, const KillCounts& n) {
  std::cout << what << ": " << n.kills << " kills: " << n.left_old << " left the old folder, " << n.left_new
            << " the new one (" << n.restored << " put back by the next writer after a two-rename swap); "
            << n.left_litter << " left temporaries, which every rerun removed\n";
  ::testing::Test::RecordProperty("kills", n.kills);
  ::testing::Test::RecordProperty("left_old", n.left_old);
  ::testing::Test::RecordProperty("left_new", n.left_new);
  ::testing::Test::RecordProperty("left_litter", n.left_litter);
  EXPECT_EQ(n.left_old + n.left_new, n.kills);
  EXPECT_GT(n.left_old, 0);     // some kills landed before the swap...
  EXPECT_GT(n.left_litter, 0);  // ... and some mid-write
}

// Two survey runs: three channels, and four with another seed (the second adds a channel, as a
// resurvey of a road may).
std::array<fs::path, 2> TwoSurveys(const fs::path& dir) {
  return {MakeSurvey(dir, "a", 3, 3000, 1), MakeSurvey(dir, "b", 4, 3000, 2)};
}

TEST(KilledWrite, IngestLeavesTheOldOrTheNewFolderAtEveryMoment) {
  const fs::path dir = FreshDir("kill_ingest");
  const auto s = TwoSurveys(dir);
  const KillCounts n = KillAndRerun({{{"ingest", s[0].string()}, {"ingest", s[1].string()}}}, dir, 20, 20240611,
                                    /*two_renames=*/false);
  Report("ingest", n);
}

TEST(KilledWrite, PsdLeavesTheOldOrTheNewFolderAtEveryMomentWithEitherSwap) {
  const fs::path dir = FreshDir("kill_psd");
  const auto s = TwoSurveys(dir);
  for (int i = 0; i < 2; ++i) {
    const fs::path in = dir / ("i" + std::to_string(i));
    ASSERT_EQ(Trackride({.args = {"ingest", s[i].string(), "--out", in.string()}}, dir).code, 0);
  }
  const KillCounts n = KillAndRerun({{{"psd", (dir / "i0").string()}, {"psd", (dir / "i1").string()}}}, dir, 20,
                                    7, /*two_renames=*/true);
  Report("psd", n);
}

}  // namespace
}  // namespace trackride::folders
