// The HDF5 form of the per-row data (core/hdf5_table.h): the same values as the CSV form, the
// same bytes for the same values, and a file that is not the one written refused before HDF5
// parses it.
#include "core/hdf5_table.h"

#include <gtest/gtest.h>
#include <hdf5.h>
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <functional>
#include <limits>
#include <thread>

#include "core/artefact.h"
#include "core/channel_io.h"
#include "core/error.h"
#include "core/spectrum_io.h"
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
    const auto cols =
        ReadHdf5Columns(dir / "t.h5", "t.h5", sha, "t.json", "hdf5_sha256", {"masked", "x"},
                        {"0|1", "m"}, {Hdf5Type::kUint8, Hdf5Type::kFloat64}, 3);
    EXPECT_EQ(cols[0], (std::vector<double>{0, 1, 0}));
    EXPECT_EQ(cols[1][0], 1.5);
    EXPECT_TRUE(std::isnan(cols[1][1]));
    EXPECT_EQ(cols[1][2], -2.25);
    try {
      ReadHdf5Columns(dir / "t.h5", "t.h5", sha, "t.json", "hdf5_sha256", {"y"}, {"m"},
                      {Hdf5Type::kFloat64}, 3);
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

// A file whose hash matches (its JSON made to agree) but whose dataset is not the plain one
// trackride writes: one that would read another file, or whose length has no bytes behind it
// and would size memory by a count. Each is refused, naming the dataset, before a value is read.
class ForgedHdf5 : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = FreshDir("h5_forged");
    WriteChannelArtefact(dir_, testing::TwoSegmentChart(100, 5));
    json_ = ReadJsonFile(dir_ / "cross_level.json");
  }
  // Replaces cross_level.h5 by a file holding "segment" as written and a "roll_rad" made by
  // `make` (given the file and the rows), with `rows` samples in the JSON; the reader's message.
  std::string MessageFor(hsize_t rows, const std::function<void(hid_t, hsize_t)>& make) {
    const fs::path h5 = dir_ / "cross_level.h5";
    {
      Hdf5TableWriter w(h5, rows);
      w.AddColumn("segment", "1", Hdf5Type::kUint32);
      w.Finish();
    }
    const hid_t f = H5Fopen(h5.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    make(f, rows);
    H5Fclose(f);
    Json j = json_;
    j["hdf5_sha256"] = Sha256File(h5);
    j["samples"] = rows;
    j["segments"][1]["samples"] = rows - 100;
    WriteFile(dir_ / "cross_level.json", j.dump(2));
    try {
      ReadChannelArtefact(dir_ / "cross_level.json");
    } catch (const InputError& e) {
      return e.what();
    }
    return "no error";
  }
  static void Unit(hid_t d) {
    const hid_t text = H5Tcopy(H5T_C_S1);
    H5Tset_size(text, 4);
    const hid_t scalar = H5Screate(H5S_SCALAR);
    const hid_t a = H5Acreate2(d, "unit", text, scalar, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, text, "rad");
    H5Aclose(a);
    H5Sclose(scalar);
    H5Tclose(text);
  }
  // A dataset "roll_rad" of `rows` values of `type` with the creation properties `dcpl`.
  static void Dataset(hid_t f, hsize_t rows, hid_t type, hid_t dcpl, bool chunked = false) {
    const hsize_t max[1] = {H5S_UNLIMITED};
    const hid_t space = H5Screate_simple(1, &rows, chunked ? max : nullptr);
    const hid_t d = H5Dcreate2(f, "roll_rad", type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
    Unit(d);
    H5Dclose(d);
    H5Sclose(space);
  }
  fs::path dir_;
  Json json_;
};

TEST_F(ForgedHdf5, ALengthWithoutItsBytesIsRefusedBeforeAnythingIsAllocated) {
  // 10^11 rows (800 GB of doubles) in a file of a few kB: contiguous but never written.
  const std::string m = MessageFor(100000000000ULL, [](hid_t f, hsize_t rows) {
    Dataset(f, rows, H5T_IEEE_F64LE, H5P_DEFAULT);
  });
  EXPECT_NE(m.find("cross_level.h5: roll_rad: expected its 100000000000 values stored in the file"),
            std::string::npos)
      << m;
  // The same length in compressed chunks: not the layout trackride writes.
  const std::string c = MessageFor(100000000000ULL, [](hid_t f, hsize_t rows) {
    const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    const hsize_t chunk[1] = {1024};
    H5Pset_chunk(dcpl, 1, chunk);
    H5Pset_deflate(dcpl, 6);
    Dataset(f, rows, H5T_IEEE_F64LE, dcpl, true);
    H5Pclose(dcpl);
  });
  EXPECT_NE(c.find("roll_rad: expected a contiguous dataset without filters or external storage"),
            std::string::npos)
      << c;
}

TEST_F(ForgedHdf5, ValuesFromAnotherFileAreNeverRead) {
  // External storage: the dataset's raw values in /etc/passwd.
  const std::string ext = MessageFor(200, [](hid_t f, hsize_t rows) {
    const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_external(dcpl, "/etc/passwd", 0, rows * 8);
    Dataset(f, rows, H5T_IEEE_F64LE, dcpl);
    H5Pclose(dcpl);
  });
  EXPECT_NE(ext.find("roll_rad: expected a contiguous dataset without filters or external storage"),
            std::string::npos)
      << ext;
  // A link to a dataset of another file.
  const std::string link = MessageFor(200, [](hid_t f, hsize_t) {
    H5Lcreate_external("other.h5", "/roll_rad", f, "roll_rad", H5P_DEFAULT, H5P_DEFAULT);
  });
  EXPECT_NE(link.find("roll_rad: expected a dataset in this file, not a link"), std::string::npos)
      << link;
  // Numbers of another type than trackride writes.
  const std::string type =
      MessageFor(200, [](hid_t f, hsize_t rows) { Dataset(f, rows, H5T_IEEE_F32LE, H5P_DEFAULT); });
  EXPECT_NE(type.find("roll_rad: expected 64-bit little-endian floats"), std::string::npos) << type;
}

// A spectrum's values are checked as in its CSV form: finite or missing, a mask of 0 or 1.
TEST(Hdf5Spectrum, AnInfiniteValueOrAMaskOtherThanZeroOrOneIsRefusedAtItsRow) {
  const fs::path dir = FreshDir("h5_spectrum");
  SpectrumArtefact a;
  a.survey = {"Ellington", "arterial", "1983-10-04", 0.762, ""};
  a.channel = testing::TwoSegmentChart(100, 7).channel;
  Spectrum& s = a.spectrum;
  s.name = "cl";
  s.quantity = Quantity::kCrossLevel;
  s.instrument = Instrument::kTilt;
  s.value_unit = "rad";
  s.bin_width = 0.01;
  for (int k = 0; k < 10; ++k) {
    s.frequency.push_back(k * 0.01);
    s.density.push_back(1e-6);
    s.dof.push_back(2);
    s.masked.push_back(k == 0 ? 1 : 0);
  }
  const std::string name = WriteSpectrumArtefact(dir, a);
  Json j = ReadJsonFile(dir / name);
  // The file rewritten with one value changed, its hash put in the JSON; the reader's message.
  const auto message = [&](std::size_t column, std::size_t row, double value) {
    std::vector<std::vector<double>> cols{s.frequency, s.density, s.dof, {}};
    cols[3].assign(s.masked.begin(), s.masked.end());
    cols[column][row] = value;
    {
      Hdf5TableWriter w(dir / "cl.psd.h5", 10);
      for (std::size_t c = 0; c < 4; ++c) {
        const Json& col = j["columns"][c];
        const Hdf5Type type = c == 3 ? Hdf5Type::kUint8 : Hdf5Type::kFloat64;
        w.Write(w.AddColumn(col["name"].get<std::string>(), col["unit"].get<std::string>(), type),
                0, cols[c]);
      }
      j["hdf5_sha256"] = w.Finish();
    }
    WriteFile(dir / name, j.dump(2));
    try {
      ReadSpectrumArtefact(dir / name);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message(2, 3, 2), "no error");  // the values as written: read back
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_NE(message(2, 4, inf).find(
                "cl.psd.h5: dof[4]: expected a finite number or NaN (a missing value), got inf"),
            std::string::npos)
      << message(2, 4, inf);
  EXPECT_NE(message(0, 9, -inf).find("frequency_cpm[9]: expected a finite"), std::string::npos);
  EXPECT_NE(message(3, 5, 2).find("cl.psd.h5: masked[5]: expected 0 or 1"), std::string::npos)
      << message(3, 5, 2);
}

// A write that fails for want of space (here a file size limit) leaves no file, names the
// system's reason, and the next write in the same process works: trackride run goes on with the
// next survey. (HDF5 1.10 keeps a file it failed to close half open; the writer never touches
// it again.)
TEST(Hdf5TableWriter, AFailedWriteLeavesNoFileAndTheNextOneWorks) {
  const fs::path dir = FreshDir("h5_full");
  const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
  rlimit old{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old), 0);
  rlimit small = old;
  small.rlim_cur = 100000;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  std::string error;
  try {
    Hdf5TableWriter w(dir / "big.h5", 100000);  // 800 kB of values
    w.Write(w.AddColumn("x", "m"), 0, std::vector<double>(100000, 1.5));
    w.Finish();
  } catch (const InputError& e) {
    error = e.what();
  }
  ::setrlimit(RLIMIT_FSIZE, &old);
  std::signal(SIGXFSZ, old_handler);
  EXPECT_NE(error.find("big.h5: --out: could not write the HDF5 file completely"),
            std::string::npos)
      << error;
  EXPECT_NE(error.find("File too large"), std::string::npos) << error;
  EXPECT_FALSE(fs::exists(dir / "big.h5"));

  Hdf5TableWriter w(dir / "next.h5", 3);
  w.Write(w.AddColumn("x", "m"), 0, std::vector<double>{1, 2, 3});
  const std::string sha = w.Finish();
  EXPECT_EQ(ReadHdf5Columns(dir / "next.h5", "next.h5", sha, "next.json", "hdf5_sha256", {"x"},
                            {"m"}, {Hdf5Type::kFloat64}, 3)[0],
            (std::vector<double>{1, 2, 3}));
}

}  // namespace
}  // namespace trackride
