// The thesis's figures for its criteria (chapter 4) and the criteria files' errors.
#include <gtest/gtest.h>
#include <gmock/gmock.h>

#include <cmath>
#include <fstream>

#include "core/units.h"
#include "speeds/criteria.h"

namespace trackride::speeds {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const fs::path kCriteriaDir = fs::path(TRACKRIDE_SOURCE_DIR) / "data" / "criteria";

double Deg(double d) { return d * kPi / 180; }

TEST(Nadal, RatioIs134ForSeventyDegreesAndFrictionPointThree) {
  // eq 4.19: (tan 70 - 0.3) / (1 + 0.3 tan 70) = 1.3417; the thesis prints 1.34.
  EXPECT_NEAR(NadalRatio(Deg(70), 0.3), 1.34, 0.005);
  // With no friction the ratio is tan(delta) (eq 4.12).
  EXPECT_DOUBLE_EQ(NadalRatio(Deg(70), 0), std::tan(Deg(70)));
}

TEST(ImpulseLimit, EquationFourTwentyOneGivesPointZeroTwoFour) {
  // eq 4.21 values in eq 4.16 (erratum 9): 1.3417 (pi/2) sqrt(750 * 0.02 / (11600 * 9.80665)) = 0.02414.
  const ImpulseParameters p{.gyration_over_gauge = 1, .wheelset_weight_n = 750, .wheel_load_n = 11600,
                            .flange_depth_m = 0.02};
  EXPECT_NEAR(ImpulseCoefficient_s(NadalRatio(Deg(70), 0.3), p), 0.024, 0.0005);
}

TEST(Rounding, OneSignificantFigureAsTheThesisRounds) {
  EXPECT_DOUBLE_EQ(RoundSignificant(1.0734, 1), 1.0);    // eq 4.20
  EXPECT_DOUBLE_EQ(RoundSignificant(0.01931, 1), 0.02);  // eq 4.23
  EXPECT_DOUBLE_EQ(RoundSignificant(0.01931, 0), 0.01931);
  EXPECT_DOUBLE_EQ(RoundSignificant(2.71828, 3), 2.72);
}

TEST(KinematicLimits, TwistIsOneDegreeInOnePointThreeThreeMetres) {
  // eq 4.32: h = 25 mm, 2a = 0.76 m, 2b = 2.5 m: h/(4ab) = 0.013158 rad/m = 1 deg in 1.3265 m.
  EXPECT_NEAR(MetresPerDegree(TwistLimit_rad_per_m(0.025, 0.76, 2.5)), 1.33, 0.005);
}

TEST(KinematicLimits, ChangeOfGradientIsOneDegreeInOnePointSevenEightMetres) {
  // eq 4.34: z_c = 0.1 m, c = 2.26 m: z_c/(2 c^2) = 0.0097893 rad/m = 1 deg in 1.7829 m.
  EXPECT_NEAR(MetresPerDegree(GradientChangeLimit_rad_per_m(0.1, 2.26)), 1.78, 0.005);
}

TEST(Criteria, ShippedFilesGiveTheThesisLimits) {
  const CriteriaSet c = LoadCriteria(kCriteriaDir);
  EXPECT_NEAR(c.wheel_climb.nadal_ratio, 1.3417, 1e-4);
  EXPECT_NEAR(c.wheel_climb.steady_exact, 1.0734, 1e-4);
  EXPECT_DOUBLE_EQ(c.wheel_climb.steady_limit, 1.0);       // eq 4.20
  EXPECT_NEAR(c.wheel_climb.impulse_exact_s, 0.0193, 1e-4);
  EXPECT_DOUBLE_EQ(c.wheel_climb.impulse_limit_s, 0.02);   // eq 4.23
  EXPECT_DOUBLE_EQ(c.wheel_lift.limit, 0.8);               // eq 4.28
  EXPECT_DOUBLE_EQ(c.kinematic.gradient_change_margin, 0.5);
  EXPECT_EQ(c.files.size(), 3u);
}

TEST(Criteria, ImpulseLimitTakesOverOnlyForShortImpulses) {
  const CriteriaSet c = LoadCriteria(kCriteriaDir);
  // t1 = 1/(2f) (eq 4.26): 0.02/t1 = 0.04 f exceeds the steady limit 1 above 25 Hz.
  EXPECT_DOUBLE_EQ(c.wheel_climb.LimitAt(10), 1.0);
  EXPECT_DOUBLE_EQ(c.wheel_climb.LimitAt(25), 1.0);
  EXPECT_NEAR(c.wheel_climb.LimitAt(50), 2.0, 1e-12);
}

TEST(RideBoundary, FollowsTheShapeRulesAtNominalCentres) {
  const CriteriaSet c = LoadCriteria(kCriteriaDir);
  const Exposure h1 = ParseExposure("1 h", "t"), h4 = ParseExposure("4 h", "t"), m1 = ParseExposure("1 min", "t");
  // z: a_ref sqrt(4/f) below 4 Hz, flat 4-8 Hz, a_ref f/8 above.
  EXPECT_DOUBLE_EQ(c.ride.Limit(RideAxis::kZ, h1, 1.0), 1.18 * 2);
  EXPECT_DOUBLE_EQ(c.ride.Limit(RideAxis::kZ, h1, 2.5), 1.18 * std::sqrt(4 / 2.5));
  EXPECT_DOUBLE_EQ(c.ride.Limit(RideAxis::kZ, h1, 4.0), 1.18);
  EXPECT_DOUBLE_EQ(c.ride.Limit(RideAxis::kZ, h1, 6.3), 1.18);
  EXPECT_DOUBLE_EQ(c.ride.Limit(RideAxis::kZ, h4, 8.0), 0.53);
  EXPECT_DOUBLE_EQ(c.ride.Limit(RideAxis::kZ, h4, 16.0), 0.53 * 2);
  // xy: flat to 2 Hz, a_ref f/2 above.
  EXPECT_DOUBLE_EQ(c.ride.Limit(RideAxis::kXY, h1, 1.25), 0.85);
  EXPECT_DOUBLE_EQ(c.ride.Limit(RideAxis::kXY, h4, 8.0), 0.355 * 4);
  // The two levels corroborated independently (a 1976 RAE report): 1.2 m/s^2 for 1 h at
  // 5 Hz, 2.8 m/s^2 for 1 min.
  EXPECT_NEAR(c.ride.Limit(RideAxis::kZ, h1, 5.0), 1.2, 0.03);
  EXPECT_DOUBLE_EQ(c.ride.Limit(RideAxis::kZ, m1, 5.0), 2.8);
}

TEST(RideBoundary, RefusesAnExposureItDoesNotTabulate) {
  const CriteriaSet c = LoadCriteria(kCriteriaDir);
  try {
    c.ride.Limit(RideAxis::kZ, ParseExposure("3 h", "occupant.exposure"), 4.0, "occupant.exposure");
    FAIL() << "3 h is not tabulated";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("occupant.exposure"));
    EXPECT_THAT(e.what(), HasSubstr("2.5 h"));
  }
  EXPECT_THROW(ParseExposure("one hour", "x"), InputError);
  EXPECT_THROW(ParseExposure("-1 h", "x"), InputError);
  EXPECT_DOUBLE_EQ(ParseExposure("25 min", "x").minutes, 25);
}

// A copy of the shipped criteria with one file's text replaced.
class CriteriaFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("trackride_criteria_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    for (const auto& e : fs::directory_iterator(kCriteriaDir)) fs::copy_file(e.path(), dir_ / e.path().filename());
  }
  void TearDown() override { fs::remove_all(dir_); }
  void Replace(const std::string& file, const std::string& from, const std::string& to) {
    std::ifstream in(dir_ / file);
    std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto at = s.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    s.replace(at, from.size(), to);
    std::ofstream(dir_ / file) << s;
  }
  std::string Error() {
    try {
      LoadCriteria(dir_);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
  fs::path dir_;
};

TEST_F(CriteriaFileTest, AMissingKeyIsNamedWithItsFile) {
  Replace("derailment.toml", "friction = 0.3", "");
  const std::string e = Error();
  EXPECT_THAT(e, HasSubstr("criteria/derailment.toml"));
  EXPECT_THAT(e, HasSubstr("wheel_climb.friction"));
}

TEST_F(CriteriaFileTest, AnOutOfRangeValueIsNamedWithItsLine) {
  Replace("derailment.toml", "margin = 0.8                # the JNR", "margin = 8                # the JNR");
  const std::string e = Error();
  EXPECT_THAT(e, HasSubstr("criteria/derailment.toml:"));
  EXPECT_THAT(e, HasSubstr("wheel_climb.margin"));
  EXPECT_THAT(e, HasSubstr("[0.1, 1]"));
}

TEST_F(CriteriaFileTest, AMisspeltKeyGetsASuggestion) {
  Replace("kinematic.toml", "twist_margin = 1.0", "twist_margn = 1.0");
  EXPECT_THAT(Error(), HasSubstr("did you mean \"twist_margin\""));
}

TEST_F(CriteriaFileTest, ABoundaryThatJumpsIsRefused) {
  Replace("iso2631_fdp.toml", "reference_hz = 8.0\nexponent = 1.0", "reference_hz = 4.0\nexponent = 1.0");
  EXPECT_THAT(Error(), HasSubstr("continuous"));
}

TEST_F(CriteriaFileTest, LevelsMustMatchTheExposures) {
  Replace("iso2631_fdp.toml", "[0.14, 0.212,", "[0.212,");
  EXPECT_THAT(Error(), HasSubstr("one level per exposure"));
}

}  // namespace
}  // namespace trackride::speeds
