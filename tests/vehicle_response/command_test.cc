// The commands' exit codes and outputs (the built trackride executable).
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "vehicle_response/catalogue.h"

namespace {

using ::testing::HasSubstr;

struct CommandRun {
  int code = -1;
  std::string out;
};

CommandRun Trackride(const std::string& args) {
  const std::string cmd = std::string(TRACKRIDE_BINARY) + " " + args + " 2>&1";
  CommandRun r;
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return r;
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), p) != nullptr) r.out += buf.data();
  const int status = pclose(p);
  r.code = WEXITSTATUS(status);
  return r;
}

TEST(ValidationCommand, DocsValidationMdIsWhatTheModelsGiveNow) {
  // docs/validation.md is generated (scripts/validation.sh): a change to a model or to the
  // report must come with the regenerated file, so the document never describes older models.
  const CommandRun r = Trackride("modes --validation");
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream in(std::string(TRACKRIDE_SOURCE_DIR) + "/docs/validation.md", std::ios::binary);
  const std::string doc((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_TRUE(r.out == doc) << "docs/validation.md is out of date: run scripts/validation.sh";
}

TEST(VehiclesCommand, ListsTheCatalogue) {
  const CommandRun r = Trackride("vehicles");
  EXPECT_EQ(r.code, 0) << r.out;
  for (const char* n : {"two_axle_car", "two_axle_locomotive", "gondola_car", "unit_train", "wheelset",
                        "pair_of_wheels", "suspensionless_vehicle", "suspensionless_locomotive"}) {
    EXPECT_THAT(r.out, HasSubstr(n));
  }
}

TEST(ModesCommand, JsonGivesTheTwoAxleCarPitch) {
  const CommandRun r = Trackride("modes two_axle_car --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  bool pitch = false;
  for (const auto& m : j["modes"]) {
    if (m["dominant_dof"] == "car_body.pitch") {
      pitch = true;
      const double hz = m["damped_hz"].get<double>();
      EXPECT_NEAR(hz, 6.6, 0.2);
    }
  }
  EXPECT_TRUE(pitch);
}

TEST(ModesCommand, CreepModelWithoutSpeedIsExit2) {
  const CommandRun r = Trackride("modes wheelset");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr("--speed-mph"));
}

TEST(RespondCommand, PrintsBandRmsWithUnits) {
  const CommandRun r = Trackride("respond two_axle_car --speed-mph 15 --input vertical_profile:5e-8:4");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_THAT(r.out, HasSubstr("front_of_vehicle[m/s2]"));
  EXPECT_THAT(r.out, HasSubstr("15 mph (24.14 km/h"));
  EXPECT_THAT(r.out, HasSubstr("km/h"));
}

TEST(RespondCommand, JsonIsReproducible) {
  const std::string args = "respond gondola_car --speed-mph 20 --input vertical_profile:5e-8:4 --json";
  const CommandRun a = Trackride(args), b = Trackride(args);
  ASSERT_EQ(a.code, 0) << a.out;
  EXPECT_EQ(a.out, b.out);
  const auto j = nlohmann::json::parse(a.out);
  EXPECT_EQ(j["bands"].size(), 14u);
  EXPECT_EQ(j["outputs"][0]["band_rms"].size(), 14u);
}

TEST(RespondCommand, TransferGivesHAndOmegaSquaredHOnTheDefaultGrid) {
  const CommandRun r = Trackride("respond two_axle_car --speed-mph 15 --transfer --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["frequency_hz"].size(), 200u);  // 0.1 ... 20 Hz in 0.1 Hz steps
  const double f = j["frequency_hz"][99].get<double>();
  const double mag = j["outputs"][0]["magnitude"][99].get<double>();
  const double acc = j["outputs"][0]["acceleration_magnitude"][99].get<double>();
  EXPECT_NEAR(acc, std::pow(2 * 3.14159265358979 * f, 2) * mag, 1e-9 * acc);
  EXPECT_NEAR(j["outputs"][1]["magnitude"][0].get<double>(), 1.0, 0.01);  // centre at 0.1 Hz
}

TEST(RespondCommand, StepInOneRailSettlesToHalfTheStep) {
  const CommandRun r = Trackride("respond two_axle_car --speed-mph 13 --step-rail-mm 12 --duration-s 3 --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["outputs"][1]["displacement"].back().get<double>(), 0.006, 1e-6);  // centre: (z_l + z_r)/2
}

TEST(RespondCommand, WrongInputQuantityIsExit2) {
  const CommandRun r = Trackride("respond two_axle_car --speed-mph 15 --input lateral_alignment:5e-6:2");
  EXPECT_EQ(r.code, 2) << r.out;
}

TEST(RespondCommand, MalformedVehicleFileIsExit2NamingFileLineAndElement) {
  const auto path = std::filesystem::temp_directory_path() / "trackride_bad_vehicle.toml";
  std::ofstream(path) << "[vehicle]\nname = \"bad\"\nplane = \"vertical\"\n"
                         "[[body]]\nname = \"car\"\nmass_kg = 100\n"
                         "[[input]]\nname = \"w\"\ndistance_m = 0\n"
                         "[[element]]\nname = \"spring\"\nfrom = \"cr\"\nto = \"w\"\nstiffness = 1e6\n"
                         "[[output]]\nname = \"o\"\nbody = \"car\"\n";
  const CommandRun r = Trackride("respond " + path.string() + " --speed-mph 15 --input vertical_profile:5e-8:4");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr("trackride_bad_vehicle.toml:10"));
  EXPECT_THAT(r.out, HasSubstr("element spring"));
  std::filesystem::remove(path);
}

// SHA-256 by the system's sha256sum, independent of trackride's own hashing.
std::string SystemSha256(const std::string& path) {
  const CommandRun r = [&] {
    CommandRun c;
    FILE* p = popen(("sha256sum '" + path + "'").c_str(), "r");
    std::array<char, 4096> buf{};
    while (p != nullptr && std::fgets(buf.data(), buf.size(), p) != nullptr) c.out += buf.data();
    if (p != nullptr) c.code = WEXITSTATUS(pclose(p));
    return c;
  }();
  return r.out.substr(0, r.out.find(' '));
}

void ExpectProvenance(const nlohmann::json& j, const std::string& command, const std::string& path,
                      const std::string& file_on_disk) {
  ASSERT_TRUE(j.contains("provenance")) << j.dump();
  const auto& p = j["provenance"];
  EXPECT_EQ(p["command"], command);
  EXPECT_FALSE(p["trackride_version"].get<std::string>().empty());
  EXPECT_TRUE(p["options"].is_object());
  ASSERT_GE(p["inputs"].size(), 1u);
  EXPECT_EQ(p["inputs"][0]["path"], path);
  const std::string want = SystemSha256(file_on_disk);
  ASSERT_EQ(want.size(), 64u);
  EXPECT_EQ(p["inputs"][0]["sha256"], want);
}

TEST(Provenance, EveryJsonOutputNamesTheVehicleFileAndItsHash) {
  const std::string cat = trackride::vehicle_response::CatalogueDir() + "/two_axle_car.toml";
  for (const char* args : {"modes two_axle_car --json",
                           "respond two_axle_car --speed-mph 15 --transfer --json",
                           "respond two_axle_car --speed-mph 13 --step-rail-mm 12 --duration-s 0.1 --json",
                           "respond two_axle_car --speed-mph 15 --input vertical_profile:5e-8:4 --json"}) {
    SCOPED_TRACE(args);
    const CommandRun r = Trackride(args);
    ASSERT_EQ(r.code, 0) << r.out;
    const auto j = nlohmann::json::parse(r.out);
    ExpectProvenance(j, std::string(args).substr(0, std::string(args).find(' ')),
                     "catalogue/two_axle_car.toml", cat);
    EXPECT_EQ(j["provenance"]["options"]["vehicle"], "two_axle_car");
  }
}

TEST(Provenance, AUsersFileIsRecordedByThePathAsGiven) {
  const auto path = std::filesystem::temp_directory_path() / "trackride_prov_vehicle.toml";
  std::ofstream(path) << "[vehicle]\nname = \"one\"\nplane = \"vertical\"\n"
                         "[[body]]\nname = \"car\"\nmass_kg = 100\n"
                         "[[input]]\nname = \"w\"\ndistance_m = 0\n"
                         "[[element]]\nname = \"spring\"\nfrom = \"car\"\nto = \"w\"\nstiffness = 1e6\n"
                         "[[output]]\nname = \"o\"\nbody = \"car\"\n";
  for (const std::string& args : {"modes " + path.string() + " --json",
                                 "respond " + path.string() + " --speed-mph 10 --transfer --json"}) {
    SCOPED_TRACE(args);
    const CommandRun r = Trackride(args);
    ASSERT_EQ(r.code, 0) << r.out;
    ExpectProvenance(nlohmann::json::parse(r.out), args.substr(0, args.find(' ')), path.string(), path.string());
  }
  std::filesystem::remove(path);
}

}  // namespace
