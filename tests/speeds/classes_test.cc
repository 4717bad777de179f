// The shipped vehicle classes: every one reads, its checks name outputs its models have, and a
// malformed class file is refused with its file, line and key.
#include <gtest/gtest.h>
#include <gmock/gmock.h>

#include <fstream>

#include "pipeline/vehicle_model.h"
#include "speeds/search.h"
#include "test_util.h"
#include "vehicle_response/catalogue.h"

namespace trackride::speeds {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const fs::path kClasses = fs::path(TRACKRIDE_SOURCE_DIR) / "data" / "classes";

using testing::Criteria;

TEST(Classes, EveryShippedClassBuildsItsChecksAgainstItsModels) {
  const auto names = ClassNames(kClasses);
  for (const char* n : {"two_axle_car", "gondola_car", "gondola_car_wheelsets", "unit_train", "two_axle_locomotive",
                        "suspensionless_locomotive"}) {
    EXPECT_THAT(names, ::testing::Contains(n));
  }
  for (const std::string& name : names) {
    SCOPED_TRACE(name);
    const VehicleClass c = LoadClass(name, kClasses, Criteria().ride);
    EXPECT_EQ(c.name, name);  // the file's stem is its name
    std::unique_ptr<pipeline::VehicleResponseModel> v, l;
    if (!c.vertical_model.empty()) {
      v = std::make_unique<pipeline::VehicleResponseModel>(vehicle_response::LoadVehicle(c.vertical_model),
                                                           vehicle_response::BandOptions{});
      EXPECT_EQ(v->input_quantity(), Quantity::kVerticalProfile);
    }
    if (!c.lateral_model.empty()) {
      l = std::make_unique<pipeline::VehicleResponseModel>(vehicle_response::LoadVehicle(c.lateral_model),
                                                           vehicle_response::BandOptions{});
      EXPECT_EQ(l->input_quantity(), Quantity::kLateralAlignment);
    }
    const auto checks = BuildChecks(c, {.vertical = v.get(), .lateral = l.get()}, Criteria());
    EXPECT_EQ(checks.size(), c.occupants.size() + c.wheels.size());
    for (const Occupant& o : c.occupants) {
      // Thesis §4.2.3: passengers 1 h, drivers 4 h.
      EXPECT_EQ(o.exposure.label, o.role == Role::kPassenger ? "1 h" : "4 h") << o.name;
    }
  }
}

TEST(Classes, AnUnknownNameGetsTheClosestOne) {
  try {
    LoadClass("two_axle_cra", kClasses, Criteria().ride);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().field, "classes");
    EXPECT_THAT(e.what(), HasSubstr("did you mean \"two_axle_car\""));
  }
}

class ClassFileTest : public ::testing::Test {
 protected:
  std::string Error(const std::string& text) {
    const fs::path p = fs::temp_directory_path() / ("trackride_class_" + std::to_string(::getpid()) + ".toml");
    std::ofstream(p) << text;
    std::string what;
    try {
      LoadClassFile(p, "my_class.toml", Criteria().ride);
    } catch (const InputError& e) {
      what = e.what();
    }
    fs::remove(p);
    return what;
  }
  static constexpr char kHead[] =
      "[class]\nname = \"x\"\ndescription = \"d\"\nsource = \"s\"\nmanriding = true\nvertical = \"two_axle_car\"\n";
};

TEST_F(ClassFileTest, WheelClimbOnTheVerticalModelIsRefusedAtItsLine) {
  const std::string e = Error(std::string(kHead) +
                              "[[wheel]]\nname = \"w\"\nmodel = \"vertical\"\noutput = \"front_wheel\"\n"
                              "criterion = \"wheel_climb\"\nforce_mass_kg = 150\nwheel_load_n = 3000\n");
  EXPECT_THAT(e, HasSubstr("my_class.toml:11:"));
  EXPECT_THAT(e, HasSubstr("wheel[0].criterion"));
}

TEST_F(ClassFileTest, AnExposureTheBoundaryDoesNotTabulateIsRefused) {
  const std::string e = Error(std::string(kHead) +
                              "[[occupant]]\nname = \"p\"\nmodel = \"vertical\"\noutput = \"centre\"\n"
                              "role = \"passenger\"\nexposure = \"3 h\"\n");
  EXPECT_THAT(e, HasSubstr("occupant[0].exposure"));
  EXPECT_THAT(e, HasSubstr("expected one of"));
}

TEST_F(ClassFileTest, AModelTheClassDoesNotHaveIsRefused) {
  const std::string e = Error(std::string(kHead) +
                              "[[occupant]]\nname = \"p\"\nmodel = \"lateral\"\noutput = \"sway\"\nrole = \"driver\"\n");
  EXPECT_THAT(e, HasSubstr("occupant[0].model"));
  EXPECT_THAT(e, HasSubstr("no lateral model"));
}

TEST_F(ClassFileTest, HalfAGeometryIsRefused) {
  EXPECT_THAT(Error(std::string(kHead) + "[geometry]\nwheelbase_m = 1.4\n"), HasSubstr("flange_depth_m"));
}

}  // namespace
}  // namespace trackride::speeds
