// The HDF5 form of the per-row data (core/hdf5_table.h): the same values as the CSV form, the
// same bytes for the same values, and a file that is not the one written refused before HDF5
// parses it.
#include "core/hdf5_table.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "core/artefact.h"
#include "core/channel_io.h"
#include "core/error.h"
#include "files.h"

namespace trackride {
namespace {

namespace fs = std::filesystem;
using testing::FreshDir;
using testing::Slurp;

// The second segment is longer than the writer's block of distances (65 536 rows).
ChannelArtefact TwoSegmentChannel() {
  ChannelArtefact a = testing::TwoSegmentChart(70000, 11);
  a.write_id = "0123456789abcdef";
  return a;
}

TEST(Hdf5Channel, ReadsBackWhatTheCsvFormReadsBackBitForBit) {
  const fs::path h5 = FreshDir("h5_channel"), csv = FreshDir("h5_channel_csv");
  const ChannelArtefact a = TwoSegmentChannel();
  WriteChannelArtefact(h5, a, DataFormat::kHdf5);
  WriteChannelArtefact(csv, a, DataFormat::kCsv);
  EXPECT_TRUE(fs::exists(h5 / "cross_level.h5"));
  EXPECT_FALSE(fs::exists(h5 / "cross_level.csv"));
  const Json j = ReadJsonFile(h5 / "cross_level.json");
  EXPECT_EQ(j["hdf5"], "cross_level.h5");
  EXPECT_EQ(j["hdf5_sha256"], Sha256File(h5 / "cross_level.h5"));
  EXPECT_FALSE(j.contains("csv"));

  const ChannelArtefact b = ReadChannelArtefact(h5 / "cross_level.json");
  const ChannelArtefact c = ReadChannelArtefact(csv / "cross_level.json");
  ASSERT_EQ(b.channel.segments.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(b.channel.segments[k].start_m, a.channel.segments[k].start_m);
    EXPECT_EQ(b.channel.segments[k].values, a.channel.segments[k].values);  // exact
    EXPECT_EQ(c.channel.segments[k].values, a.channel.segments[k].values);
  }
  EXPECT_EQ(b.channel.gaps.size(), 1u);
  EXPECT_EQ(b.write_id, a.write_id);

  // The JSON differs only in the data file's name and hash.
  Json jh = j, jc = ReadJsonFile(csv / "cross_level.json");
  for (const char* k : {"hdf5", "hdf5_sha256"}) jh.erase(k);
  for (const char* k : {"csv", "csv_sha256"}) jc.erase(k);
  EXPECT_EQ(jh, jc);
}

TEST(Hdf5Channel, TheSameValuesGiveTheSameBytesAtAnotherTime) {
  const fs::path first = FreshDir("h5_bytes_1"), second = FreshDir("h5_bytes_2");
  const ChannelArtefact a = TwoSegmentChannel();
  WriteChannelArtefact(first, a);
  // HDF5 stores object times by default, at a resolution of one second.
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));
  WriteChannelArtefact(second, a);
  EXPECT_EQ(Slurp(first / "cross_level.h5"), Slurp(second / "cross_level.h5"));
  EXPECT_EQ(Slurp(first / "cross_level.json"), Slurp(second / "cross_level.json"));
}

TEST(Hdf5Channel, AChangedOrTruncatedFileIsRefusedByItsHash) {
  const fs::path dir = FreshDir("h5_changed");
  WriteChannelArtefact(dir, TwoSegmentChannel());
  const std::string bytes = Slurp(dir / "cross_level.h5");
  // One flipped bit in the values, the header, or a file cut short: never parsed.
  for (const std::size_t at : {bytes.size() - 8, std::size_t{3}, std::size_t{200}}) {
    std::string changed = bytes;
    changed[at] = static_cast<char>(changed[at] ^ 1);
    WriteFile(dir / "cross_level.h5", changed);
    try {
      ReadChannelArtefact(dir / "cross_level.json");
      FAIL() << "expected a ForeignFileError for a change at byte " << at;
    } catch (const ForeignFileError& e) {
      EXPECT_EQ(e.where().field, "hdf5_sha256");
      EXPECT_NE(std::string(e.what()).find("cross_level.h5 is another"), std::string::npos)
          << e.what();
    }
  }
  WriteFile(dir / "cross_level.h5", bytes.substr(0, bytes.size() / 2));
  EXPECT_THROW(ReadChannelArtefact(dir / "cross_level.json"), ForeignFileError);
  fs::remove(dir / "cross_level.h5");
  try {
    ReadChannelArtefact(dir / "cross_level.json");
    FAIL() << "expected an InputError for a missing file";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("expected a readable HDF5 file"), std::string::npos)
        << e.what();
  }
}

// A file of the right hash but the wrong contents (the JSON's hash made to match): refused by
// what is wrong in it, naming the dataset.
TEST(Hdf5Channel, AConsistentButWrongFileIsRefusedNamingTheDataset) {
  const fs::path dir = FreshDir("h5_wrong");
  WriteChannelArtefact(dir, TwoSegmentChannel());
  Json j = ReadJsonFile(dir / "cross_level.json");
  const auto rewrite = [&](const std::string& value_unit, std::uint64_t rows, double segment,
                           double value = 0.001) {
    Hdf5TableWriter w(dir / "cross_level.h5", rows);
    const std::size_t v = w.AddColumn("roll_rad", value_unit);
    const std::size_t s = w.AddColumn("segment", "1", Hdf5Type::kUint32);
    w.Write(v, 0, std::vector<double>(rows, value));
    w.Write(s, 0, std::vector<double>(rows, segment));
    j["hdf5_sha256"] = w.Finish();
    WriteFile(dir / "cross_level.json", j.dump(2));
  };
  const auto message = [&] {
    try {
      ReadChannelArtefact(dir / "cross_level.json");
    } catch (const ForeignFileError& e) {
      return std::string("foreign: ") + e.what();
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  rewrite("m", 70100, 0);
  EXPECT_NE(message().find("cross_level.h5: roll_rad: expected the unit \"rad\""),
            std::string::npos)
      << message();
  rewrite("rad", 70099, 0);
  EXPECT_NE(message().find("roll_rad: expected 70100 values"), std::string::npos) << message();
  // The segment indices themselves are not read (the JSON's segments[] are; the hash ties the
  // two together), but the dataset must be there.
  {
    Hdf5TableWriter w(dir / "cross_level.h5", 70100);
    w.Write(w.AddColumn("roll_rad", "rad"), 0, std::vector<double>(70100, 0.001));
    j["hdf5_sha256"] = w.Finish();
    WriteFile(dir / "cross_level.json", j.dump(2));
  }
  EXPECT_NE(message().find("cross_level.h5: segment: expected a dataset segment"),
            std::string::npos)
      << message();
  rewrite("rad", 70100, 0);
  EXPECT_EQ(message(), "no error");
  j["segments"][1]["samples"] = 69999;  // the segments do not add up to samples
  WriteFile(dir / "cross_level.json", j.dump(2));
  EXPECT_NE(
      message().find(
          "segments.samples: expected segments of 70100 samples in all (samples), found 70099"),
      std::string::npos)
      << message();
}

TEST(Hdf5TableWriter, KeepsNaNAndRefusesWhatAnIntegerColumnCannotHold) {
  const fs::path dir = FreshDir("h5_writer");
  {
    Hdf5TableWriter w(dir / "t.h5", 3);
    const std::size_t x = w.AddColumn("x", "m");
    const std::size_t m = w.AddColumn("masked", "0|1", Hdf5Type::kUint8);
    w.Write(x, 0, std::vector<double>{1.5, std::nan(""), -2.25});
    EXPECT_THROW(w.Write(m, 0, std::vector<double>{0, 1, 0.5}), std::logic_error);
    EXPECT_THROW(w.Write(m, 0, std::vector<double>{0, 256, 1}), std::logic_error);
    EXPECT_THROW(w.Write(x, 2, std::vector<double>{1, 2}), std::logic_error);  // past the last row
    w.Write(m, 0, std::vector<double>{0, 1, 0});
    const std::string sha = w.Finish();
    const auto cols = ReadHdf5Columns(dir / "t.h5", "t.h5", sha, "t.json", "hdf5_sha256",
                                      {"masked", "x"}, {"0|1", "m"}, 3);
    EXPECT_EQ(cols[0], (std::vector<double>{0, 1, 0}));
    EXPECT_EQ(cols[1][0], 1.5);
    EXPECT_TRUE(std::isnan(cols[1][1]));
    EXPECT_EQ(cols[1][2], -2.25);
    try {
      ReadHdf5Columns(dir / "t.h5", "t.h5", sha, "t.json", "hdf5_sha256", {"y"}, {"m"}, 3);
      FAIL() << "expected an InputError";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), "t.h5: y: expected a dataset y");
    }
  }
  {
    Hdf5TableWriter unfinished(dir / "u.h5", 3);
    unfinished.AddColumn("x", "m");
  }
  EXPECT_FALSE(fs::exists(dir / "u.h5"));  // an error on the way leaves no part of it
}

}  // namespace
}  // namespace trackride
