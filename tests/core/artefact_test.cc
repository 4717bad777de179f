#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

#include "core/artefact.h"
#include "core/channel_io.h"
#include "core/error.h"
#include "files.h"

namespace trackride {
namespace {

namespace fs = std::filesystem;
using testing::FreshDir;
using testing::Slurp;

TEST(Sha256, MatchesTheFips180Vectors) {
  // FIPS 180-2 appendix B.1 and B.2.
  Sha256 abc;
  abc.Update("abc", 3);
  EXPECT_EQ(abc.HexDigest(), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  Sha256 two;
  const std::string m = "abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq";
  two.Update(m.data(), 20);
  two.Update(m.data() + 20, m.size() - 20);  // incremental updates give the same digest
  EXPECT_EQ(two.HexDigest(), "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

TEST(FormatDouble, ReadsBackToTheSameBits) {
  std::mt19937_64 rng(7);
  for (int i = 0; i < 10000; ++i) {
    const double v = std::ldexp(static_cast<double>(rng() >> 11), static_cast<int>(rng() % 200) - 150) *
                     ((rng() & 1) ? -1 : 1);
    EXPECT_EQ(std::stod(FormatDouble(v)), v);
  }
  EXPECT_EQ(FormatDouble(0.36), "0.36");
  EXPECT_EQ(FormatDouble(1e-8), "1e-08");
}

TEST(FormatFixed, GivesTheDecimalsAskedForRoundedToNearestAndLargeValuesWhole) {
  EXPECT_EQ(FormatFixed(3.14159, 2), "3.14");
  EXPECT_EQ(FormatFixed(0.125, 2), "0.12");  // 0.125 is exact: a tie, to even
  EXPECT_EQ(FormatFixed(0.375, 2), "0.38");
  EXPECT_EQ(FormatFixed(2.0, 0), "2");
  EXPECT_EQ(FormatFixed(-0.004, 2), "-0.00");
  // 1e300 has 301 digits before the point: none is cut off.
  const std::string big = FormatFixed(1e300, 1);
  ASSERT_EQ(big.size(), 303u);
  EXPECT_EQ(big.substr(0, 4), "1000");
  EXPECT_EQ(big.substr(big.size() - 2), ".0");
  EXPECT_EQ(FormatFixed(-std::numeric_limits<double>::max(), 17).size(), 1 + 309 + 1 + 17u);
}

TEST(WriteFileAtomically, LeavesOnlyTheFinishedFile) {
  const fs::path dir = FreshDir("atomic");
  WriteFileAtomically(dir / "a.txt", "first");
  WriteFileAtomically(dir / "a.txt", "second");
  EXPECT_EQ(Slurp(dir / "a.txt"), "second");
  int files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1);  // no temporary left behind
  EXPECT_THROW(WriteFileAtomically(dir / "missing" / "b.txt", "x"), InputError);
}

TEST(WriteFileAtomically, RemovesTheTemporaryOfAKilledWriterOnly) {
  const fs::path dir = FreshDir("atomic_stale");
  std::ofstream(dir / "a.txt.tmp-999999999") << "left by a process that is gone";  // above any pid_max
  std::ofstream(dir / "a.txt.tmp-1") << "init is alive: its file is not ours to remove";
  WriteFileAtomically(dir / "a.txt", "new");
  EXPECT_FALSE(fs::exists(dir / "a.txt.tmp-999999999"));
  EXPECT_TRUE(fs::exists(dir / "a.txt.tmp-1"));
  EXPECT_EQ(Slurp(dir / "a.txt"), "new");
}

TEST(StreamedFile, WritesEveryPieceInOrderAndHashesWhatItWrote) {
  const fs::path dir = FreshDir("streamed");
  // Pieces of every size from 1 byte to past a block (1 MiB), about 5 MiB in all.
  std::string expected;
  {
    StreamedFile f(dir / "a.csv");
    std::mt19937 rng(7);
    for (int i = 0; i < 300; ++i) {
      std::string piece(std::uniform_int_distribution<std::size_t>(1, 40000)(rng), 'a' + static_cast<char>(i % 26));
      if (i == 150) piece.assign((std::size_t{1} << 20) + 3, 'z');
      expected += piece;
      if (i % 2 == 0) {
        f.Append(piece);
      } else {
        f.text() += piece;
        f.WriteFullBlocks();
      }
    }
    AppendDouble(f.text(), 0.1);
    expected += "0.1";
    const std::string sha = f.Finish();
    EXPECT_EQ(sha, Sha256Hex(expected));
    EXPECT_THROW(f.Finish(), std::logic_error);
  }
  EXPECT_EQ(Slurp(dir / "a.csv"), expected);
  EXPECT_EQ(Sha256File(dir / "a.csv"), Sha256Hex(expected));
}

TEST(StreamedFile, AFileNotFinishedIsRemovedAndAnUnwritableFolderNamesTheFile) {
  const fs::path dir = FreshDir("streamed_unfinished");
  {
    StreamedFile f(dir / "a.csv");
    f.Append(std::string((std::size_t{1} << 20) + 10, 'x'));  // a block is already on disk
    EXPECT_TRUE(fs::exists(dir / "a.csv"));
  }  // an error on the way: no part of the file stays
  EXPECT_FALSE(fs::exists(dir / "a.csv"));
  try {
    StreamedFile f(dir / "missing" / "a.csv");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, (dir / "missing" / "a.csv").string());
    EXPECT_EQ(e.where().field, "--out");
  }
}

TEST(SafeFileStem, KeepsPortableCharactersOnly) {
  EXPECT_EQ(SafeFileStem("cross-level"), "cross-level");
  EXPECT_EQ(SafeFileStem("left rail/2"), "left_rail_2");
  EXPECT_EQ(SafeFileStem(".hidden"), "_.hidden");
}

TEST(ChannelArtefact, RoundTripsBitForBit) {
  const fs::path dir = FreshDir("channel");
  const ChannelArtefact a = testing::TwoSegmentChart(70, 3);
  const Channel& c = a.channel;
  const std::string stem = WriteChannelArtefact(dir, a, DataFormat::kCsv);
  EXPECT_EQ(stem, "cross_level");
  const std::string csv = Slurp(dir / "cross_level.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "distance_m,roll_rad,segment");

  const ChannelArtefact b = ReadChannelArtefact(dir / "cross_level.json");
  EXPECT_EQ(b.channel.name, c.name);
  EXPECT_EQ(b.channel.quantity, c.quantity);
  EXPECT_EQ(*b.channel.half_base_m, 1.25);
  ASSERT_EQ(b.channel.segments.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(b.channel.segments[k].start_m, c.segments[k].start_m);
    EXPECT_EQ(b.channel.segments[k].values, c.segments[k].values);  // exact equality
  }
  EXPECT_EQ(b.channel.gaps.size(), 1u);
  EXPECT_EQ(b.survey.road, "Main arterial road");

  // Same artefact, same bytes.
  const fs::path again = FreshDir("channel_again");
  WriteChannelArtefact(again, a, DataFormat::kCsv);
  EXPECT_EQ(Slurp(again / "cross_level.csv"), csv);
  EXPECT_EQ(Slurp(again / "cross_level.json"), Slurp(dir / "cross_level.json"));
}

TEST(StageIndex, RejectsTheOutputOfAnotherStage) {
  const fs::path dir = FreshDir("index");
  WriteStageIndex(dir, {"psd", {"A", "B", "1983-01-01", 0.762, ""}, {"x.json"}, Json::object()});
  EXPECT_EQ(ReadStageIndex(dir, "psd").items, std::vector<std::string>{"x.json"});
  try {
    ReadStageIndex(dir, "ingest");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("expected output of trackride ingest, found psd"), std::string::npos);
  }
  EXPECT_THROW(ReadStageIndex(dir / "nowhere", "ingest"), InputError);
}

}  // namespace
}  // namespace trackride
