// What a user gave trackride is never lost or silently changed: an --out that is, contains or
// lies inside an input is refused, a folder holding a user's file is not replaced; and a
// reader trusts only files of its folder and of one write (exit 2 otherwise, without echoing
// a foreign file's contents).
#include <functional>
#include <iostream>

#include "core/artefact.h"
#include "core/channel_io.h"
#include "folders.h"

namespace trackride::folders {
namespace {

using nlohmann::ordered_json;

// The bytes of every file below `dir` (the survey folder, data files, artefacts), to show an
// input is unchanged.
std::string Fingerprint(const fs::path& dir) {
  std::string f;
  const Snapshot files = *SnapshotOf(dir);  // kept: a range-for over the temporary's contents dangles
  for (const auto& [name, bytes] : files) f += name + "\n" + Sha256Hex(bytes) + "\n";
  return f;
}

// A survey run whose data file lies in a subfolder: sub/survey.toml, sub/data/xl.csv.
fs::path SurveyWithDataFolder(const fs::path& dir) {
  const fs::path sub = dir / "sub";
  fs::create_directories(sub / "data");
  WriteText(sub / "survey.toml",
            "[survey]\ncolliery = \"Test\"\nroad = \"Overlap\"\ndate = 1983-10-04\ngauge_m = 0.762\n\n"
            "[[channel]]\nname = \"xl\"\nfile = \"data/xl.csv\"\nquantity = \"cross_level\"\ninstrument = \"direct\"\n"
            "format = \"logged\"\nx = { column = \"x\", units = \"m\" }\ny = { column = \"y\", units = \"mm\" }\n");
  std::string csv = "x,y\n";
  for (int i = 0; i < 400; ++i) csv += std::to_string(i) + "," + std::to_string((i * 37) % 11 - 5) + "\n";
  WriteText(sub / "data" / "xl.csv", csv);
  return sub;
}

struct Overlap {
  std::vector<std::string> args;  // the command, with --out
  std::string relation;           // "it is", "it lies inside", "it contains"
};

TEST(OutOverlappingAnInput, IsRefusedWithExitTwoAndTheInputUnchanged) {
  const fs::path dir = FreshDir("overlap");
  const fs::path sub = SurveyWithDataFolder(dir);
  const std::string i = (dir / "i").string(), p = (dir / "p").string(), v = (dir / "v").string(),
                    f = (dir / "f").string();
  ASSERT_EQ(Trackride({.args = {"ingest", sub.string(), "--out", i}}, dir).code, 0);
  ASSERT_EQ(Trackride({.args = {"psd", i, "--out", p}}, dir).code, 0);
  ASSERT_EQ(Trackride({.args = {"invert", p, "--out", v}}, dir).code, 0);
  ASSERT_EQ(Trackride({.args = {"fit", v, "--out", f}}, dir).code, 0);
  WriteText(dir / "spec.toml", SynthSpec(1, 200, 1));
  fs::create_symlink(dir / "i", dir / "link-to-i");
  const std::vector<Overlap> cases{
      {{"ingest", sub.string(), "--out", (sub / "data").string()}, "it lies inside the input"},
      {{"ingest", (sub / "survey.toml").string(), "--out", (sub / "data").string()}, "it lies inside the input"},
      {{"ingest", sub.string(), "--out", sub.string()}, "it is the input"},
      {{"ingest", sub.string(), "--out", dir.string()}, "it contains the input"},
      {{"psd", i, "--out", i}, "it is the input"},
      {{"psd", i, "--out", i + "/"}, "it is the input"},
      {{"psd", i, "--out", (dir / "i" / "sub").string()}, "it lies inside the input"},
      {{"psd", i, "--out", (dir / "link-to-i").string()}, "it is the input"},
      {{"invert", p, "--out", p}, "it is the input"},
      {{"fit", v, "--out", v}, "it is the input"},
      {{"synth", (dir / "spec.toml").string(), "--out", dir.string()}, "it contains the input"},
  };
  const std::string before = Fingerprint(dir);
  const fs::path logs = FreshDir("overlap_logs");
  for (const Overlap& c : cases) {
    const Result r = Trackride({.args = c.args}, logs);
    std::string line;
    for (const auto& a : c.args) line += a + " ";
    EXPECT_EQ(r.code, 2) << line << r.err;
    EXPECT_NE(r.err.find("--out: expected a folder apart from the inputs; " + c.relation), std::string::npos)
        << line << r.err;
    std::cout << r.err;
  }
  EXPECT_EQ(Fingerprint(dir), before);  // nothing written, no lock or staging left anywhere
}

TEST(OutHoldingAUsersFile, IsNotReplaced) {
  const fs::path dir = FreshDir("user_file");
  const fs::path s = MakeSurvey(dir, "a", 1, 500, 1);
  const fs::path out = dir / "out";
  fs::create_directories(out);
  WriteText(out / "notes.txt", "mine");
  Result r = Trackride({.args = {"ingest", s.string(), "--out", out.string()}}, dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("it holds \"notes.txt\", which trackride did not write there"), std::string::npos) << r.err;
  EXPECT_EQ(ReadAll(out / "notes.txt"), "mine");
  // Into a folder trackride wrote, a user's file added later is kept the same way.
  fs::remove(out / "notes.txt");
  ASSERT_EQ(Trackride({.args = {"ingest", s.string(), "--out", out.string()}}, dir).code, 0);
  WriteText(out / "notes.txt", "mine");
  r = Trackride({.args = {"ingest", s.string(), "--out", out.string()}}, dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(ReadAll(out / "notes.txt"), "mine");
  // A file as the target.
  r = Trackride({.args = {"ingest", s.string(), "--out", (out / "notes.txt").string()}}, dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("it is a file"), std::string::npos) << r.err;
}

class HostileArtefacts : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = FreshDir("hostile");
    a_ = MakeSurvey(dir_, "a", 1, 2000, 1);
    // The CSV form, whose files a test can spoil by hand; the HDF5 form beside it.
    ASSERT_EQ(
        Trackride({.args = {"ingest", a_.string(), "--out", (dir_ / "ref").string(), "--csv"}},
                  dir_)
            .code,
        0);
    ASSERT_EQ(
        Trackride({.args = {"ingest", a_.string(), "--out", (dir_ / "ref_h5").string()}}, dir_)
            .code,
        0);
  }
  // A fresh copy of the ingest output (`from`: "ref", CSV, or "ref_h5"), to be spoilt.
  fs::path Copy(const std::string& name, const std::string& from = "ref") {
    const fs::path c = dir_ / name;
    fs::remove_all(c);
    fs::copy(dir_ / from, c);
    return c;
  }
  static ordered_json Json(const fs::path& p) { return ordered_json::parse(ReadAll(p)); }
  static void Put(const fs::path& p, const ordered_json& j) { WriteText(p, j.dump(2) + "\n"); }
  // A fresh copy of the ingest output with its JSON `file` changed by `spoil`.
  fs::path Spoilt(const std::string& name, const std::string& file,
                  const std::function<void(ordered_json&)>& spoil,
                  const std::string& from = "ref") {
    const fs::path c = Copy(name, from);
    ordered_json j = Json(c / file);
    spoil(j);
    Put(c / file, j);
    return c;
  }
  // psd of `in`: exit 2, naming `needle`, never the contents of `secret`.
  void ExpectRefused(const fs::path& in, const std::string& needle, const std::string& secret = "") {
    const Result r = Trackride({.args = {"psd", in.string(), "--out", (dir_ / "psd").string()}}, dir_);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
    if (!secret.empty()) {
      EXPECT_EQ(r.err.find(secret), std::string::npos) << r.err;
    }
    EXPECT_FALSE(fs::exists(dir_ / "psd")) << "nothing is written";
    std::cout << r.err;
  }
  fs::path dir_, a_;
};

TEST_F(HostileArtefacts, Hdf5FilesNamedOutsideTheFolderOrOfAnotherWriteAreRefused) {
  ASSERT_TRUE(fs::exists(dir_ / "ref_h5" / "ch1.h5"));
  ExpectRefused(
      Spoilt(
          "h5_passwd", "ch1.json", [](ordered_json& j) { j["hdf5"] = "/etc/passwd"; }, "ref_h5"),
      "hdf5: expected a file name in the artefact's folder");
  ExpectRefused(
      Spoilt(
          "h5_up", "ch1.json", [](ordered_json& j) { j["hdf5"] = "../ref_h5/ch1.h5"; }, "ref_h5"),
      "hdf5: expected a file name in the artefact's folder");
  // Not HDF5 at all, under the right name: refused by its hash before HDF5 reads it.
  fs::path c = Copy("h5_text", "ref_h5");
  WriteText(c / "ch1.h5", ReadAll("/etc/passwd"));
  ExpectRefused(
      c, "ch1.json: hdf5_sha256: expected the SHA-256 of the HDF5 file written with this file");
  // The HDF5 file of another write.
  const fs::path b = MakeSurvey(dir_, "b", 1, 2000, 2);
  ASSERT_EQ(
      Trackride({.args = {"ingest", b.string(), "--out", (dir_ / "refb_h5").string()}}, dir_).code,
      0);
  c = Copy("h5_mixed", "ref_h5");
  fs::copy_file(dir_ / "refb_h5" / "ch1.h5", c / "ch1.h5", fs::copy_options::overwrite_existing);
  ExpectRefused(
      c, "ch1.json: hdf5_sha256: expected the SHA-256 of the HDF5 file written with this file");
  // Counts in range but not what the file holds: refused before anything is allocated for them.
  ExpectRefused(
      Spoilt(
          "h5_samples", "ch1.json", [](ordered_json& j) { j["samples"] = 1000000000000ULL; },
          "ref_h5"),
      "segments.samples: expected segments of 1000000000000 samples in all (samples), found 2000");
  ExpectRefused(
      Spoilt(
          "h5_both", "ch1.json",
          [](ordered_json& j) { j["samples"] = j["segments"][0]["samples"] = 1000000000000ULL; },
          "ref_h5"),
      "expected 1000000000000 values as");
}

TEST_F(HostileArtefacts, FilesNamedOutsideTheFolderAreNeverOpened) {
  const std::string passwd = ReadAll("/etc/passwd");
  const std::string secret = passwd.substr(0, passwd.find('\n'));  // its first line, e.g. "root:x:0:0:..."
  ExpectRefused(Spoilt("csv_passwd", "ch1.json", [](ordered_json& j) { j["csv"] = "/etc/passwd"; }),
                "csv: expected a file name in the artefact's folder", secret);
  ExpectRefused(Spoilt("csv_up", "ch1.json", [](ordered_json& j) { j["csv"] = "../ref/ch1.csv"; }),
                "csv: expected a file name in the artefact's folder");
  const std::string hostname = ReadAll("/etc/hostname");
  ExpectRefused(Spoilt("index_hostname", "index.json", [](ordered_json& j) { j["items"] = {"/etc/hostname"}; }),
                "items: expected a file name in the artefact's folder", hostname.substr(0, hostname.find('\n')));
  const fs::path c = Spoilt("index_link", "index.json", [](ordered_json& j) { j["items"] = {"evil.json"}; });
  fs::create_symlink("/etc/passwd", c / "evil.json");
  ExpectRefused(c, "links out of it", secret);
}

TEST_F(HostileArtefacts, SizesAreBoundedAndCheckedBeforeAnythingIsAllocated) {
  for (const ordered_json& bad : {ordered_json(-1), ordered_json(1e18), ordered_json(2.5), ordered_json("3")}) {
    ExpectRefused(Spoilt("samples", "ch1.json", [&](ordered_json& j) { j["samples"] = bad; }),
                  "samples: expected a whole number from 0 to");
    ExpectRefused(Spoilt("segment_samples", "ch1.json", [&](ordered_json& j) { j["segments"][0]["samples"] = bad; }),
                  "segments.samples: expected a whole number from 0 to");
  }
  // In range, but not what the CSV holds.
  ExpectRefused(Spoilt("samples_big", "ch1.json", [](ordered_json& j) { j["samples"] = 1000000000000ULL; }),
                "samples: expected the 2000 rows of ch1.csv");

  // A spectrum's bins, read by invert.
  const fs::path psd = dir_ / "psd_ok";
  ASSERT_EQ(Trackride({.args = {"psd", (dir_ / "ref").string(), "--out", psd.string()}}, dir_).code, 0);
  for (const ordered_json& bad : {ordered_json(-1), ordered_json(1e18)}) {
    const fs::path p = dir_ / "psd_bad";
    fs::remove_all(p);
    fs::copy(psd, p);
    ordered_json s = Json(p / "ch1.psd.json");
    s["spectrum"]["bins"] = bad;
    Put(p / "ch1.psd.json", s);
    const Result r = Trackride({.args = {"invert", p.string(), "--out", (dir_ / "inv").string()}}, dir_);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("spectrum.bins: expected a whole number"), std::string::npos) << r.err;
  }
}

TEST_F(HostileArtefacts, AnotherFormatVersionIsRefused) {
  for (const ordered_json& version : {ordered_json(1), ordered_json(3), ordered_json(1e30)}) {
    for (const char* file : {"ch1.json", "index.json"}) {
      ExpectRefused(Spoilt("version", file, [&](ordered_json& j) { j["format_version"] = version; }),
                    std::string(file) + ": format_version: expected");
    }
  }
}

TEST_F(HostileArtefacts, AFolderMixingTwoWritesIsRefused) {
  const fs::path b = MakeSurvey(dir_, "b", 1, 2000, 2);  // the same channel name, another road
  ASSERT_EQ(
      Trackride({.args = {"ingest", b.string(), "--out", (dir_ / "refb").string(), "--csv"}}, dir_)
          .code,
      0);
  // A channel of the other write beside the index of this one (what a kill used to leave).
  fs::path c = Copy("mixed");
  fs::copy_file(dir_ / "refb" / "ch1.json", c / "ch1.json", fs::copy_options::overwrite_existing);
  fs::copy_file(dir_ / "refb" / "ch1.csv", c / "ch1.csv", fs::copy_options::overwrite_existing);
  ExpectRefused(c, "ch1.json: write_id: expected " + Json(c / "index.json")["write_id"].get<std::string>());
  // Only the CSV of the other write.
  c = Copy("mixed_csv");
  fs::copy_file(dir_ / "refb" / "ch1.csv", c / "ch1.csv", fs::copy_options::overwrite_existing);
  ExpectRefused(c, "ch1.json: csv_sha256: expected the SHA-256 of the CSV written with this file");
}

}  // namespace
}  // namespace trackride::folders
