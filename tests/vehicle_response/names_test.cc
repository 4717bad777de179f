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

}  // namespace
}  // namespace trackride::vehicle_response
