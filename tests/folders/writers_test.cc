// Two writers of one folder, and a disk that fills up mid-write: the folder is always one
// complete write, the old one is kept when the new one cannot be finished, and nothing is left
// beside it.
#include <sys/mount.h>

#include <chrono>
#include <iostream>
#include <thread>

#include "folders.h"

namespace trackride::folders {
namespace {

TEST(ConcurrentWriters, OneWaitsForTheOtherAndTheFolderIsOneWhole) {
  const fs::path dir = FreshDir("concurrent");
  const std::array<fs::path, 2> s{MakeSurvey(dir, "a", 3, 2000, 1), MakeSurvey(dir, "b", 4, 2000, 2)};
  std::array<Snapshot, 2> refs;
  for (int i = 0; i < 2; ++i) {
    const fs::path ref = dir / ("ref" + std::to_string(i));
    ASSERT_EQ(Trackride({.args = {"ingest", s[i].string(), "--out", ref.string()}}, dir).code, 0);
    refs[i] = *SnapshotOf(ref);
  }
  const fs::path out = dir / "out";
  int pairs = 0, a_last = 0, b_last = 0;
  for (int k = 0; k < 10; ++k) {
    std::array<pid_t, 2> pids;
    for (int i = 0; i < 2; ++i) {
      pids[i] = Spawn({.args = {"ingest", s[(i + k) % 2].string(), "--out", out.string()},
                       .env = {"TRACKRIDE_TEST_WRITE_DELAY_MS=3"},
                       .err = dir / ("err" + std::to_string(i) + ".txt")});
    }
    for (int i = 0; i < 2; ++i) EXPECT_EQ(Wait(pids[i]), 0) << ReadAll(dir / ("err" + std::to_string(i) + ".txt"));
    const std::optional<Snapshot> now = SnapshotOf(out);
    EXPECT_TRUE(now == refs[0] || now == refs[1]) << "pair " << k << " mixed two writes";
    (now == refs[0] ? a_last : b_last) += 1;
    EXPECT_EQ(Temporaries(out), std::vector<std::string>{}) << "pair " << k;
    ++pairs;
  }
  std::cout << "concurrent ingests: " << pairs << " pairs, each left one whole write (" << a_last << " a, " << b_last
            << " b), no temporaries\n";
}

TEST(ConcurrentWriters, ASecondWriterThatMayNotWaitExitsTwoNamingTheHolder) {
  const fs::path dir = FreshDir("holder");
  const fs::path s = MakeSurvey(dir, "a", 4, 2000, 1);
  const fs::path out = dir / "out";
  const pid_t first = Spawn({.args = {"ingest", s.string(), "--out", out.string()},
                             .env = {"TRACKRIDE_TEST_WRITE_DELAY_MS=100"}});
  // The lock file holds the holder's pid once it has the lock.
  const fs::path lock = dir / ".out.trackride-lock";
  for (int i = 0; i < 500 && ReadAll(lock).empty(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  const Result second =
      Trackride({.args = {"ingest", s.string(), "--out", out.string()}, .env = {"TRACKRIDE_LOCK_WAIT_S=0"}}, dir);
  EXPECT_EQ(second.code, 2) << second.err;
  EXPECT_NE(second.err.find("--out"), std::string::npos) << second.err;
  EXPECT_NE(second.err.find("another trackride process (pid " + std::to_string(first) + ")"), std::string::npos)
      << second.err;
  std::cout << "second writer: " << second.err;
  EXPECT_EQ(Wait(first), 0);
  EXPECT_TRUE(fs::exists(out / "index.json"));
  EXPECT_EQ(Temporaries(out), std::vector<std::string>{});
}

// A write that fails for want of space: exit 2 naming the reason, the old folder in place
// byte for byte, no temporary beside it.
void ExpectFullDiskKeepsTheOldFolder(const Result& r, const fs::path& out, const Snapshot& old,
                                     const std::string& reason) {
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find(reason), std::string::npos) << r.err;
  EXPECT_EQ(SnapshotOf(out), old);
  EXPECT_EQ(Temporaries(out), std::vector<std::string>{});
}

TEST(FullDisk, AFileSizeLimitKeepsTheOldFolder) {
  const fs::path dir = FreshDir("fsize");
  const fs::path small = MakeSurvey(dir, "small", 1, 200, 1), large = MakeSurvey(dir, "large", 3, 20000, 2);
  const fs::path out = dir / "out";
  ASSERT_EQ(Trackride({.args = {"ingest", small.string(), "--out", out.string()}}, dir).code, 0);
  const Snapshot old = *SnapshotOf(out);
  // Each channel's HDF5 file of the large run is ~400 kB (20 bytes a sample); no file may pass 100
  // kB.
  const Result r = Trackride({.args = {"ingest", large.string(), "--out", out.string()}, .file_size = 100000}, dir);
  ExpectFullDiskKeepsTheOldFolder(r, out, old, "File too large");
  std::cout << "RLIMIT_FSIZE: " << r.err;
  // psd of the kept folder still works: it is whole.
  EXPECT_EQ(Trackride({.args = {"psd", out.string(), "--out", (dir / "psd").string()}}, dir).code, 0);
}

// A 2 MiB tmpfs, where the test may mount one (root, or a user namespace that allows it).
TEST(FullDisk, A2MiBTmpfsKeepsTheOldFolder) {
  const fs::path dir = FreshDir("tmpfs");
  const fs::path mnt = dir / "mnt";
  fs::create_directories(mnt);
  if (::mount("tmpfs", mnt.c_str(), "tmpfs", 0, "size=2m") != 0) {
    GTEST_SKIP() << "cannot mount a tmpfs here (" << std::strerror(errno) << "); FullDisk.AFileSizeLimit* covers it";
  }
  struct Unmount {
    fs::path p;
    ~Unmount() { ::umount2(p.c_str(), MNT_DETACH); }
  } unmount{mnt};
  // Each channel's HDF5 file of the large run is ~1.2 MB (20 bytes a sample): they cannot all fit.
  const fs::path small = MakeSurvey(dir, "small", 2, 3000, 1),
                 large = MakeSurvey(dir, "large", 3, 60000, 2);
  const fs::path out = mnt / "out";
  ASSERT_EQ(Trackride({.args = {"ingest", small.string(), "--out", out.string()}}, dir).code, 0);
  const Snapshot old = *SnapshotOf(out);
  const Result r = Trackride({.args = {"ingest", large.string(), "--out", out.string()}}, dir);
  ExpectFullDiskKeepsTheOldFolder(r, out, old, "No space left on device");
  std::cout << "2 MiB tmpfs: " << r.err;
  // The space is given back: a rerun of the small survey fits beside the old folder.
  EXPECT_EQ(Trackride({.args = {"ingest", small.string(), "--out", out.string()}}, dir).code, 0);
  EXPECT_EQ(SnapshotOf(out), old);
  EXPECT_EQ(Temporaries(out), std::vector<std::string>{});
}

}  // namespace
}  // namespace trackride::folders
