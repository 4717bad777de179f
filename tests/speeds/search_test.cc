// The speed search: synthetic models whose limits are known exactly, a closed form through the
// real pipeline (the suspensionless vehicle, eq 4.2), the conservative limit never above the
// fitted one on every shipped class, the reuse path equal to the brute-force one, and the
// thesis's statements (§6.4.2, §8.5.2).
#include <gtest/gtest.h>
#include <gmock/gmock.h>

#include <cmath>
#include <fstream>
#include <functional>

#include "core/data_dir.h"
#include "core/units.h"
#include "pipeline/speeds_stage.h"
#include "pipeline/vehicle_model.h"
#include "speeds/search.h"
#include "test_util.h"
#include "vehicle_response/catalogue.h"

namespace trackride::speeds {
namespace {

namespace fs = std::filesystem;

using testing::Criteria;

// One output, one band (nominal 5 Hz, where the z boundary is flat at a_ref); its rms is
// sqrt(A / 1e-7) * limit * h(speed in mph): the ride margin is 1 / (sqrt(A/1e-7) h), known exactly.
class FakeModel : public ResponseModel {
 public:
  explicit FakeModel(std::function<double(double)> h) : h_(std::move(h)) {}
  const std::string& vehicle() const override { return name_; }
  Quantity input_quantity() const override { return Quantity::kVerticalProfile; }
  const std::vector<std::string>& output_names() const override { return outputs_; }
  bool output_is_translation(std::size_t) const override { return true; }
  const std::vector<BandInfo>& bands() const override { return bands_; }
  bool linear() const override { return true; }
  ModelResponse Evaluate(double v, const TrackInput& t) const override {
    const double rms = std::sqrt(t.a / 1e-7) * kLimit * h_(MpsToMph(v));
    return {.outputs = {OutputRms{.band_rms = {rms}, .total_rms = rms}}, .unstable_hz = std::nullopt};
  }
  static constexpr double kLimit = 1.18;  // z, 1 h, 4-8 Hz

 private:
  std::function<double(double)> h_;
  std::string name_ = "fake";
  std::vector<std::string> outputs_ = {"seat"};
  std::vector<BandInfo> bands_ = {{.nominal_hz = 5, .centre_hz = 5.0119}};
};

Check SeatCheck() {
  Check c;
  c.kind = CriterionKind::kRide;
  c.name = "passengers";
  c.output = "seat";
  c.exposure = ParseExposure("1 h", "x");
  c.band_limit_mps2 = {FakeModel::kLimit};
  return c;
}

TrackInput Input(double a) { return {.quantity = Quantity::kVerticalProfile, .a = a, .n = 4}; }

TEST(SpeedSearch, RefinesTheFirstFailureToTheHundredthOfAMile) {
  // Margin 10.005 / V: the crossing lies at 10.005 mph, so 10.00 passes and 10.01 fails.
  const FakeModel m([](double mph) { return mph / 10.005; });
  const SpeedLimit s = SearchLimit(m, SeatCheck(), Input(1e-7), Criteria(), {});
  EXPECT_FALSE(s.below_min);
  EXPECT_FALSE(s.at_max);
  EXPECT_DOUBLE_EQ(s.speed_mph, 10.0);
  EXPECT_NEAR(s.at_limit.margin, 1.0005, 1e-9);
  ASSERT_TRUE(s.at_failure);
  EXPECT_LT(s.at_failure->margin, 1);
  EXPECT_DOUBLE_EQ(*s.at_limit.band_hz, 5);
  EXPECT_TRUE(s.passing_windows_mph.empty());
}

TEST(SpeedSearch, AFasterSpeedThatPassesAgainIsReportedButNeverTheLimit) {
  // Fails from 8.003 to 9 mph, passes again up to 15.1 mph, fails above: the limit is below
  // the failing speed and the window is reported.
  const FakeModel m([](double mph) { return mph <= 9 ? mph / 8.003 : (mph <= 15.1 ? 0.5 : 2.0); });
  const SpeedLimit s = SearchLimit(m, SeatCheck(), Input(1e-7), Criteria(), {});
  EXPECT_DOUBLE_EQ(s.speed_mph, 8.0);
  EXPECT_LT(s.speed_mph, 8.003);
  ASSERT_EQ(s.passing_windows_mph.size(), 1u);
  EXPECT_DOUBLE_EQ(s.passing_windows_mph[0][0], 9.25);  // first grid speed above 9 mph
  EXPECT_DOUBLE_EQ(s.passing_windows_mph[0][1], 15.0);  // last grid speed below 15.1 mph
}

TEST(SpeedSearch, FailingAtWalkingPaceGivesNoSpeed) {
  const FakeModel m([](double) { return 3.0; });
  const SpeedLimit s = SearchLimit(m, SeatCheck(), Input(1e-7), Criteria(), {});
  EXPECT_TRUE(s.below_min);
  EXPECT_DOUBLE_EQ(s.speed_mph, 0);
}

TEST(SpeedSearch, PassingEverywhereSaysItStoppedAtTheScansEnd) {
  const FakeModel m([](double) { return 0.1; });
  SearchOptions o;
  o.max_speed_mph = 30;
  const SpeedLimit s = SearchLimit(m, SeatCheck(), Input(1e-7), Criteria(), o);
  EXPECT_TRUE(s.at_max);
  EXPECT_DOUBLE_EQ(s.speed_mph, 30);
}

TEST(SpeedSearch, RmsScalesAsTheSquareRootOfA) {
  // Four times the roughness doubles the rms: the crossing moves from 10.005 to 5.0025 mph.
  const FakeModel m([](double mph) { return mph / 10.005; });
  EXPECT_DOUBLE_EQ(SearchLimit(m, SeatCheck(), Input(4e-7), Criteria(), {}).speed_mph, 5.0);
}

VehicleClass FakeClass() {
  VehicleClass c;
  c.name = "fake_class";
  c.file = "fake.toml";
  c.vertical_model = "fake";
  c.occupants.push_back({.name = "passengers", .model = ModelPlane::kVertical, .output = "seat",
                         .role = Role::kPassenger, .axis = RideAxis::kZ, .exposure = ParseExposure("1 h", "x")});
  return c;
}

TEST(ClassSearch, ThePermissibleSpeedIsTheOneAtTheUpperEndOfA) {
  const FakeModel m([](double mph) { return mph / 10.005; });
  Roughness r = RoughnessFromDesign(Input(1e-7));
  r.upper = {Input(4e-7)};
  const ClassResult c = SearchClass(FakeClass(), {.vertical = &m}, {r}, Criteria(), {});
  ASSERT_TRUE(c.permissible_mph);
  EXPECT_DOUBLE_EQ(*c.permissible_mph, 5.0);
  EXPECT_DOUBLE_EQ(*c.at_fitted_mph, 10.0);
  // A_max(V) = A margin^2 = 1e-7 (10.005 / V)^2 at the fitted n.
  ASSERT_FALSE(c.checks[0].amax.empty());
  for (const auto& row : c.checks[0].amax) {
    EXPECT_NEAR(row.a_max, 1e-7 * std::pow(10.005 / row.speed_mph, 2), 1e-21);
  }
}

TEST(ClassSearch, AMissingInputLeavesTheClassWithoutASpeed) {
  const FakeModel m([](double mph) { return mph / 10.005; });
  TrackInput lateral = Input(1e-6);
  lateral.quantity = Quantity::kLateralAlignment;
  const ClassResult c = SearchClass(FakeClass(), {.vertical = &m}, {RoughnessFromDesign(lateral)}, Criteria(), {});
  EXPECT_FALSE(c.permissible_mph);
  EXPECT_THAT(c.gap, ::testing::HasSubstr("no vertical_profile roughness"));
  EXPECT_THAT(c.flags, ::testing::Contains("MISSING INPUT"));
}

TEST(ClassSearch, TwoRecordsOfOneQuantityUseTheRougher) {
  const FakeModel m([](double mph) { return mph / 10.005; });
  const ClassResult c = SearchClass(FakeClass(), {.vertical = &m},
                                    {RoughnessFromDesign(Input(1e-7)), RoughnessFromDesign(Input(4e-7))}, Criteria(), {});
  EXPECT_DOUBLE_EQ(*c.permissible_mph, 5.0);
}

TEST(ClassSearch, FitFlagsTravelToEveryRow) {
  const FakeModel m([](double mph) { return mph / 10.005; });
  Roughness r = RoughnessFromDesign(Input(1e-7));
  r.quality = FitQuality::kRejected;
  r.plausible = false;
  r.estimated = true;
  const ClassResult c = SearchClass(FakeClass(), {.vertical = &m}, {r}, Criteria(), {});
  EXPECT_THAT(c.checks[0].flags, ::testing::ElementsAre("ESTIMATED", "POOR FIT", "IMPLAUSIBLE"));
  EXPECT_THAT(c.flags, ::testing::ElementsAre("ESTIMATED", "POOR FIT", "IMPLAUSIBLE"));
}

// ---- the real models ----

std::unique_ptr<pipeline::VehicleResponseModel> Model(const std::string& name) {
  return std::make_unique<pipeline::VehicleResponseModel>(vehicle_response::LoadVehicle(name),
                                                          vehicle_response::BandOptions{});
}

TEST(ClosedForm, SuspensionlessVehicleLimitIsEquationFourTwo) {
  // eq 4.2: a body following the track sees a_rms = sqrt((2 pi)^4 A V^3 df) in a band of width
  // df (n = 4), so the band's limit a_lim is met at V = (a_lim^2 / ((2 pi)^4 A df))^(1/3); the
  // permissible speed is the lowest over the bands, floored to the 0.01 mph grid.
  const auto model = Model("suspensionless_vehicle");
  const double a = 2e-7;
  Check k = SeatCheck();
  k.output = "body";
  k.band_limit_mps2.clear();
  double v_star = 1e9;
  for (const vehicle_response::Band& b : vehicle_response::ThirdOctaveBands(1, 20)) {
    const double limit = Criteria().ride.Limit(RideAxis::kZ, k.exposure, b.nominal_hz);
    k.band_limit_mps2.push_back(limit);
    v_star = std::min(v_star, std::cbrt(limit * limit / (std::pow(2 * kPi, 4) * a * (b.upper_hz - b.lower_hz))));
  }
  const SpeedLimit s = SearchLimit(*model, k, Input(a), Criteria(), {});
  EXPECT_DOUBLE_EQ(s.speed_mph, std::floor(MpsToMph(v_star) * 100) / 100);
  EXPECT_NEAR(s.at_limit.margin, std::pow(MpsToMph(v_star) / s.speed_mph, 1.5), 1e-6);
}

TEST(ReferencePath, ReusedFactorisationsGiveTheBruteForceLimits) {
  for (const char* name : {"two_axle_car", "gondola_car", "unit_train_cab_lateral"}) {
    SCOPED_TRACE(name);
    const auto fast = Model(name);
    const pipeline::DirectResponseModel direct(vehicle_response::LoadVehicle(name), vehicle_response::BandOptions{});
    TrackInput t = Input(5e-8);
    if (fast->input_quantity() == Quantity::kLateralAlignment) t = {.quantity = Quantity::kLateralAlignment, .a = 2e-6, .n = 2};
    for (double mph : {3.0, 11.5, 22.25}) {  // below the lateral cab's critical speed (25.75 mph)
      const auto x = fast->Evaluate(MphToMps(mph), t).outputs, y = direct.Evaluate(MphToMps(mph), t).outputs;
      ASSERT_FALSE(x.empty());
      for (std::size_t o = 0; o < x.size(); ++o) {
        for (std::size_t b = 0; b < x[o].band_rms.size(); ++b) {
          EXPECT_NEAR(x[o].band_rms[b], y[o].band_rms[b], 1e-9 * y[o].band_rms[b]);
        }
      }
    }
  }
}

Roughness Lateral(double a) {
  return RoughnessFromDesign({.quantity = Quantity::kLateralAlignment, .a = a, .n = 2});
}

TEST(BandNodes, ResolveEveryCatalogueModelsResponse) {
  // The speeds stage's default nodes against ones 32 times as dense (each resolving the delays'
  // ripple and the modes' peaks): 1e-3 of an rms moves a limit by far less than the 0.01 mph the
  // search resolves (rms grows at least as fast as V^0.5 near a limit).
  for (const std::string& name : vehicle_response::CatalogueNames()) {
    SCOPED_TRACE(name);
    const vehicle_response::Vehicle v = vehicle_response::LoadVehicle(name);
    const pipeline::SpeedsStageOptions shipped;
    const pipeline::VehicleResponseModel coarse(
        v, {.lo_hz = shipped.band_lo_hz, .hi_hz = shipped.band_hi_hz, .points_per_band = shipped.points_per_band});
    const pipeline::VehicleResponseModel fine(v, {.lo_hz = 1, .hi_hz = 20, .points_per_band = 512});
    const bool vertical = coarse.input_quantity() == Quantity::kVerticalProfile;
    const TrackInput t{.quantity = coarse.input_quantity(), .a = vertical ? 5e-8 : 2e-6, .n = vertical ? 4.0 : 2.0};
    for (double mph : {2.0, 7.5, 15.0, 24.5}) {
      const auto x = coarse.Evaluate(MphToMps(mph), t), y = fine.Evaluate(MphToMps(mph), t);
      ASSERT_EQ(x.unstable_hz.has_value(), y.unstable_hz.has_value());
      for (std::size_t o = 0; o < x.outputs.size(); ++o) {
        for (std::size_t b = 0; b < x.outputs[o].band_rms.size(); ++b) {
          EXPECT_NEAR(x.outputs[o].band_rms[b], y.outputs[o].band_rms[b], 1e-3 * y.outputs[o].band_rms[b] + 1e-300)
              << mph << " mph, output " << o << ", band " << b;
        }
      }
    }
  }
}

TEST(Stability, ALimitNeverPassesTheCriticalSpeed) {
  // The unit train's lateral cab model hunts above 25.75 mph (its cab sway mode's damping turns
  // negative, `trackride modes unit_train_cab_lateral --critical-speed`): there is no response
  // there, every check on it fails, and a check that would otherwise pass says why.
  const auto model = Model("unit_train_cab_lateral");
  EXPECT_FALSE(model->Evaluate(MphToMps(25), {.quantity = Quantity::kLateralAlignment, .a = 1e-9, .n = 2}).unstable_hz);
  const auto above = model->Evaluate(MphToMps(26.5), {.quantity = Quantity::kLateralAlignment, .a = 1e-9, .n = 2});
  ASSERT_TRUE(above.unstable_hz);
  Check k = SeatCheck();
  k.output = "cab_driver";
  k.output_index = 0;
  k.axis = RideAxis::kXY;
  k.band_limit_mps2.assign(model->bands().size(), 100.0);  // a limit no stable response reaches
  const SpeedLimit s = SearchLimit(*model, k, {.quantity = Quantity::kLateralAlignment, .a = 1e-9, .n = 2}, Criteria(), {});
  EXPECT_GE(s.speed_mph, 25.5);
  EXPECT_LT(s.speed_mph, 25.76);
  ASSERT_TRUE(s.at_failure);
  EXPECT_TRUE(s.at_failure->unstable);
  EXPECT_NEAR(s.at_failure->freq_hz, 1.87, 0.05);
}

// The shipped classes with their models, for design inputs.
struct ShippedClass {
  VehicleClass c;
  std::unique_ptr<pipeline::VehicleResponseModel> vertical, lateral;
  ClassModels models() const { return {.vertical = vertical.get(), .lateral = lateral.get()}; }
};

ShippedClass Shipped(const std::string& name) {
  ShippedClass s;
  s.c = LoadClass(name, fs::path(TRACKRIDE_SOURCE_DIR) / "data" / "classes", Criteria().ride);
  if (!s.c.vertical_model.empty()) s.vertical = Model(s.c.vertical_model);
  if (!s.c.lateral_model.empty()) s.lateral = Model(s.c.lateral_model);
  return s;
}

TEST(ClassSearch, TheUpperEndOfAIsNeverFasterOnAnyShippedClass) {
  // Computed independently at A and at 2.5 A (not as a minimum of the two): on every class,
  // linear or with flange contact, every check's limit at the rougher track is not faster.
  for (const std::string& name : ClassNames(fs::path(TRACKRIDE_SOURCE_DIR) / "data" / "classes")) {
    SCOPED_TRACE(name);
    const ShippedClass s = Shipped(name);
    for (double a : {2e-8, 5e-7}) {
      const auto at = [&](double f) {
        std::vector<Roughness> in = {RoughnessFromDesign(Input(f * a))};
        in.push_back(Lateral(f * 40 * a));
        return SearchClass(s.c, s.models(), in, Criteria(), {});
      };
      const ClassResult lo = at(1), hi = at(2.5);
      ASSERT_EQ(lo.checks.size(), hi.checks.size());
      for (std::size_t i = 0; i < lo.checks.size(); ++i) {
        const SpeedLimit& x = lo.checks[i].at_fitted;
        const SpeedLimit& y = hi.checks[i].at_fitted;
        if (x.below_min) {
          EXPECT_TRUE(y.below_min) << lo.checks[i].check.name;
        }
        if (!y.below_min) {
          EXPECT_LE(y.speed_mph, x.speed_mph) << lo.checks[i].check.name;
        }
      }
    }
  }
}

TEST(ClassSearch, AmaxAgreesWithTheSearch) {
  // For a linear model, a ride check passes at V exactly when A <= A_max(V): the permissible
  // speed at A is below the first table speed whose A_max falls under A, and at or above every
  // table speed before it.
  const ShippedClass s = Shipped("two_axle_locomotive");
  SearchOptions o;
  o.amax_step_mph = o.step_mph;
  const double a = 5e-8;
  const ClassResult r = SearchClass(s.c, s.models(), {RoughnessFromDesign(Input(a))}, Criteria(), o);
  const CheckResult& driver = r.checks[0];
  ASSERT_EQ(driver.check.kind, CriterionKind::kRide);
  for (const auto& row : driver.amax) {
    if (row.a_max < a) {
      EXPECT_LT(driver.at_fitted.speed_mph, row.speed_mph);
      break;
    }
    EXPECT_GE(driver.at_fitted.speed_mph, row.speed_mph);
  }
}

TEST(Thesis, TwoAxleCarOnPoorTrackIsRecommendedAboutEightMph) {
  // §8.5.2: on A = 5e-7 (n = 4) "a fairly low maximum permissible speed of 8 mph is recommended
  // on the basis of the acceptability limits", read from Fig 8.9 and rounded; the model gives
  // 7.4 mph at the front seats (the thesis's point) and 7.2 at the rear (docs/validation.md).
  const ShippedClass s = Shipped("two_axle_car");
  const ClassResult r = SearchClass(s.c, s.models(), {RoughnessFromDesign(Input(5e-7)), Lateral(2e-6)}, Criteria(), {});
  const CheckResult& front = r.checks[0];
  ASSERT_EQ(front.check.output, "front_of_vehicle");
  EXPECT_GT(front.at_fitted.speed_mph, 7.0);
  EXPECT_LT(front.at_fitted.speed_mph, 8.5);
}

TEST(Thesis, GondolaCarRideIsAcceptableAboveThirtyMphOnConcreteTrack) {
  // §6.4.2: on track like Ellington's concrete road (A = 5e-8) the ride of the gondola car is
  // acceptable at speeds in excess of 30 mph.
  const ShippedClass s = Shipped("gondola_car");
  const ClassResult r = SearchClass(s.c, s.models(), {RoughnessFromDesign(Input(5e-8)), Lateral(2e-6)}, Criteria(), {});
  const CheckResult& passengers = r.checks[0];
  ASSERT_EQ(passengers.check.output, "car_body_front");
  EXPECT_TRUE(passengers.at_fitted.at_max || passengers.at_fitted.speed_mph > 30);
}

}  // namespace
}  // namespace trackride::speeds
