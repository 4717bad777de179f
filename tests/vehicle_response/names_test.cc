// The names of a vehicle's plane, degrees of freedom and directions: what a vehicle file may say
// in each plane, and the messages for a name it may not.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "test_util.h"
#include "vehicle_response/vehicle.h"

namespace trackride::vehicle_response {
namespace {

using testing::ErrorOf;

std::string Head(const std::string& plane) {
  return "[vehicle]\nname = \"v\"\nplane = \"" + plane + "\"\n";
}
const std::string kCar = "[[body]]\nname = \"car\"\nmass_kg = 1000\n";
const std::string kWheel = "[[input]]\nname = \"wheel\"\ndistance_m = 0\n";

// A spring from the car to the wheel, acting in `direction` (none: the key is left out).
std::string Spring(const std::string& direction) {
  return "[[element]]\nname = \"s\"\nfrom = \"car\"\nto = \"wheel\"\nstiffness = 1e6\n" +
         (direction.empty() ? "" : "direction = \"" + direction + "\"\n");
}
std::string Output(const std::string& direction) {
  return "[[output]]\nname = \"o\"\nbody = \"car\"\n" +
         (direction.empty() ? "" : "direction = \"" + direction + "\"\n");
}

TEST(VehicleNames, TheTablesNameEachValueAsVehicleFilesAndOutputsDo) {
  EXPECT_EQ(kPlaneNames.Alternatives(), "vertical | lateral");
  EXPECT_EQ(kDofKindNames.Alternatives(), "bounce | pitch | sway | yaw | roll");
  EXPECT_EQ(kDirectionNames.Alternatives(), "translational | pitch | yaw | roll");
  EXPECT_EQ(kOutputDirectionNames.Alternatives(), "vertical | pitch | lateral | yaw | roll");
  for (const auto& e : kOutputDirectionNames) {
    EXPECT_EQ(kOutputDirectionNames.Parse(e.name), e.value);
  }
}

TEST(VehicleNames, AnUnknownPlaneListsThePlanes) {
  EXPECT_EQ(ErrorOf(Head("vertcal") + kCar + kWheel + Spring("") + Output("")),
            "bad.toml:3:9: vehicle.plane: got \"vertcal\"; expected vertical | lateral");
}

TEST(VehicleNames, DirectionsDefaultToThePlanesAxis) {
  for (const std::string plane : {"vertical", "lateral"}) {
    const Vehicle v = ParseVehicleToml(Head(plane) + kCar + kWheel + Spring("") + Output(""), "t");
    EXPECT_EQ(kPlaneNames.Name(v.plane), plane);
    EXPECT_EQ(v.elements.at(0).direction, Direction::kTranslational);
    EXPECT_EQ(kOutputDirectionNames.Name(v.outputs.at(0).direction), plane);
    EXPECT_EQ(Assemble(v).dofs.at(0).name, plane == "vertical" ? "car.bounce" : "car.sway");
  }
}

TEST(VehicleNames, AnElementsDirectionOutsideItsPlaneListsThoseOfThePlane) {
  const std::string body = kCar + kWheel;
  EXPECT_EQ(ErrorOf(Head("vertical") + body + Spring("yaw") + Output("")),
            "bad.toml:15:13: element s.direction: expected translational | pitch");
  EXPECT_EQ(ErrorOf(Head("lateral") + body + Spring("pitch") + Output("")),
            "bad.toml:15:13: element s.direction: expected translational | yaw | roll");
  EXPECT_EQ(ErrorOf(Head("lateral") + body + Spring("twist") + Output("")),
            "bad.toml:15:13: element s.direction: expected translational | yaw | roll");
}

TEST(VehicleNames, AnOutputsDirectionOutsideItsPlaneListsThoseOfThePlane) {
  const std::string parts = kCar + kWheel + Spring("");
  EXPECT_EQ(ErrorOf(Head("vertical") + parts + Output("lateral")),
            "bad.toml:18:13: output o.direction: expected vertical | pitch");
  EXPECT_EQ(ErrorOf(Head("lateral") + parts + Output("pitch")),
            "bad.toml:18:13: output o.direction: expected lateral | yaw | roll");
}

// A vehicle file is read by the reader every data file shares (core/toml_reader.h): a key is
// located where it is written, a name at its value, and a file that is not TOML is refused in
// the same words.
TEST(VehicleNames, AVehicleFileIsCheckedAsEveryDataFileIs) {
  const std::string rest = kWheel + Spring("") + Output("");
  EXPECT_EQ(ErrorOf(Head("vertical") + "[[body]]\nname = \"car\"\nmasss_kg = 1000\n" + rest),
            "bad.toml:6:1: body.masss_kg: unknown key; did you mean \"mass_kg\"?");
  EXPECT_EQ(
      ErrorOf("stray = 1\n" + Head("vertical") + kCar + rest),
      "bad.toml:1:1: stray: unknown key; expected one of vehicle, body, input, element, wheelset, "
      "output, thesis_resonance");
  EXPECT_EQ(ErrorOf(Head("vertical") + "[[body]]\nname = \"\"\nmass_kg = 1000\n" + rest),
            "bad.toml:5:8: body.name: expected a non-empty name");
  EXPECT_THAT(ErrorOf(Head("vertical") + "x = = 1\n"),
              ::testing::StartsWith("bad.toml:4:5: expected valid TOML: "));
}

}  // namespace
}  // namespace trackride::vehicle_response
