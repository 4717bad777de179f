// Reading vehicle files and assembling eq 2.33.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "test_util.h"
#include "vehicle_response/catalogue.h"
#include "vehicle_response/vehicle.h"

namespace trackride::vehicle_response {
namespace {

using ::testing::HasSubstr;
using testing::ErrorOf;

const std::string kHead = "[vehicle]\nname = \"v\"\nplane = \"vertical\"\n";
const std::string kBody = "[[body]]\nname = \"car\"\nmass_kg = 1000\n";
const std::string kInput = "[[input]]\nname = \"wheel\"\ndistance_m = 0\n";
const std::string kOut = "[[output]]\nname = \"o\"\nbody = \"car\"\n";

TEST(VehicleFile, TwoAxleCarAssemblesToEq228WithErrata) {
  const LinearSystem s = Assemble(LoadVehicle("two_axle_car"));
  const double m = 1134, i = 1100, k = 2e6, c = 1.5e4, b = 0.69;
  ASSERT_EQ(s.n(), 2);
  ASSERT_EQ(s.p(), 2);
  EXPECT_DOUBLE_EQ(s.M(0, 0), m);
  EXPECT_DOUBLE_EQ(s.M(1, 1), i);
  // eq 2.28: bounce 2k, 2c; pitch 2 b^2 k, 2 b^2 c (erratum 2: not the c, k of eq 2.29).
  EXPECT_DOUBLE_EQ(s.K(0, 0), 2 * k);
  EXPECT_NEAR(s.K(1, 1), 2 * b * b * k, 1e-6);
  EXPECT_DOUBLE_EQ(s.L0(0, 0), 2 * c);
  EXPECT_NEAR(s.L0(1, 1), 2 * b * b * c, 1e-9);
  EXPECT_NEAR(s.K(0, 1), 0, 1e-9);
  // Erratum 1: pitch input b k (u1 - u2), nose-up positive, front wheel at +b.
  EXPECT_DOUBLE_EQ(s.D(0, 0), k);
  EXPECT_DOUBLE_EQ(s.D(0, 1), k);
  EXPECT_NEAR(s.D(1, 0), b * k, 1e-6);
  EXPECT_NEAR(s.D(1, 1), -b * k, 1e-6);
  EXPECT_NEAR(s.C(1, 0), b * c, 1e-9);
  EXPECT_FALSE(s.SpeedDependent());
}

TEST(VehicleFile, EveryCatalogueVehicleLoadsAndAssembles) {
  const auto names = CatalogueNames();
  EXPECT_GE(names.size(), 9u);
  for (const auto& n : names) {
    SCOPED_TRACE(n);
    const Vehicle v = LoadVehicle(n);
    EXPECT_EQ(v.name, n);
    EXPECT_NO_THROW(Assemble(v));
  }
}

TEST(VehicleFile, SpringToMissingBodyIsRejectedNamingElementAndLine) {
  const std::string t = kHead + kBody + kInput +
                        "[[element]]\nname = \"spring1\"\nfrom = \"carbody\"\nto = \"wheel\"\nstiffness = 1e6\n" + kOut;
  const std::string e = ErrorOf(t);
  EXPECT_THAT(e, HasSubstr("bad.toml:10"));
  EXPECT_THAT(e, HasSubstr("element spring1"));
  EXPECT_THAT(e, HasSubstr("\"carbody\" is no body or input"));
}

TEST(VehicleFile, ZeroMassIsRejected) {
  const std::string t = kHead + "[[body]]\nname = \"car\"\nmass_kg = 0\n" + kInput + kOut;
  EXPECT_THAT(ErrorOf(t), HasSubstr("body car.mass_kg: got 0"));
}

TEST(VehicleFile, OutputOnNoBodyIsRejected) {
  const std::string t = kHead + kBody + kInput +
                        "[[element]]\nname = \"s\"\nfrom = \"car\"\nto = \"wheel\"\nstiffness = 1e6\n"
                        "[[output]]\nname = \"o\"\nbody = \"nobody\"\n";
  const std::string e = ErrorOf(t);
  EXPECT_THAT(e, HasSubstr("output o.body"));
  EXPECT_THAT(e, HasSubstr("an output on no body"));
}

TEST(VehicleFile, BodyHeldByNoSpringIsRejectedAsSingular) {
  const std::string t = kHead + kBody + "[[body]]\nname = \"floating\"\nmass_kg = 10\n" + kInput +
                        "[[element]]\nname = \"s\"\nfrom = \"car\"\nto = \"wheel\"\nstiffness = 1e6\n" + kOut;
  const std::string e = ErrorOf(t);
  EXPECT_THAT(e, HasSubstr("bad.toml:7"));
  EXPECT_THAT(e, HasSubstr("floating.bounce is held by no spring"));
}

TEST(VehicleFile, OffsetOnBodyWithoutPitchIsRejected) {
  const std::string t = kHead + kBody + kInput +
                        "[[element]]\nname = \"s\"\nfrom = \"car\"\nfrom_x_m = 1\nto = \"wheel\"\nstiffness = 1e6\n" + kOut;
  EXPECT_THAT(ErrorOf(t), HasSubstr("has no pitch degree of freedom"));
}

TEST(VehicleFile, UnknownKeyIsRejectedWithItsLine) {
  const std::string t = kHead + "[[body]]\nname = \"car\"\nmas_kg = 10\n" + kInput + kOut;
  const std::string e = ErrorOf(t);
  EXPECT_THAT(e, HasSubstr("bad.toml:6"));
  EXPECT_THAT(e, HasSubstr("body.mas_kg: unknown key"));
}

TEST(VehicleFile, InvalidTomlIsAnInputErrorWithLine) {
  EXPECT_THAT(ErrorOf(kHead + "[[body]\n"), HasSubstr("bad.toml:4"));
}

TEST(VehicleFile, UnknownCatalogueNameListsTheCatalogue) {
  try {
    LoadVehicle("no_such_vehicle");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("two_axle_car"));
  }
}

TEST(VehicleFile, TrackResilienceActsInSeriesWithTheSpring) {
  const std::string t = kHead + kBody + "[[input]]\nname = \"wheel\"\ndistance_m = 0\ntrack_stiffness_n_per_m = 2e6\n" +
                        "[[element]]\nname = \"s\"\nfrom = \"car\"\nto = \"wheel\"\nstiffness = 2e6\n" + kOut;
  const LinearSystem s = Assemble(ParseVehicleToml(t, "t.toml"));
  EXPECT_DOUBLE_EQ(s.K(0, 0), 1e6);  // 2e6 in series with 2e6 (A4.1)
}

TEST(VehicleFile, WheelsetAssemblesEq51And52WithErratum3) {
  const LinearSystem s = Assemble(LoadVehicle("wheelset"));
  const double w = 6500, f = 2000 * std::pow(w, 2.0 / 3.0), a = 0.38, lam = 0.2, r0 = 0.178;
  ASSERT_EQ(s.n(), 2);  // sway, yaw
  EXPECT_NEAR(s.L1(0, 0), 2 * f, 1e-6);                   // 2 f22 / V
  EXPECT_NEAR(s.L1(1, 1), 2 * f * a * a, 1e-6);           // 2 f11 a^2 / V
  EXPECT_NEAR(s.K(0, 0), 2e6 + 5 * w, 1e-6);              // K_y + K_gt
  EXPECT_NEAR(s.K(0, 1), -2 * f, 1e-6);                   // -2 f22 psi (not psi', erratum 3)
  EXPECT_NEAR(s.K(1, 0), 2 * f * a * lam / r0, 1e-6);     // 2 f11 a lambda0 / r0
  EXPECT_NEAR(s.K(1, 1), 6e4, 1e-9);                      // K_psi
  EXPECT_NEAR(s.D(0, 0), 5 * w, 1e-9);                    // K_gt y_a
  EXPECT_NEAR(s.D(1, 0), 2 * f * a * lam / r0, 1e-6);
  EXPECT_TRUE(s.SpeedDependent());
  ASSERT_EQ(s.flanges.size(), 1u);
}

TEST(VehicleFile, IndependentWheelsHaveNoSteeringCouple) {
  const LinearSystem s = Assemble(LoadVehicle("pair_of_wheels"));
  EXPECT_EQ(s.K(1, 0), 0);
  EXPECT_EQ(s.L1(1, 1), 0);
}

}  // namespace
}  // namespace trackride::vehicle_response
