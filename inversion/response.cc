#include "inversion/response.h"

#include <cmath>

#include "core/error.h"
#include "core/units.h"

namespace trackride::inversion {
namespace {

// Omega = (k + offset) / p for integers k >= 0, within [lo, hi].
std::vector<double> Lattice(double p, double offset, double lo, double hi) {
  std::vector<double> z;
  if (hi < lo) return z;
  const double k0 = std::ceil(lo * p - offset);
  for (double k = std::max(k0, 0.0);; k += 1) {
    const double om = (k + offset) / p;
    if (om > hi) break;
    if (om >= lo) z.push_back(om);
  }
  return z;
}

}  // namespace

void AxleModel::Validate() const {
  auto check = [](double v, const char* quantity, const char* unit) {
    if (!(std::isfinite(v) && v > 0)) {
      throw ValueError(quantity, std::string("expected a value > 0 ") + unit + ", got " + FormatDouble(v));
    }
  };
  check(wheel_mass_kg, "axle.wheel_mass_kg", "kg");
  check(half_body_mass_kg, "axle.half_body_mass_kg", "kg");
  check(suspension_npm, "axle.suspension_npm", "N/m");
  check(track_npm, "axle.track_npm", "N/m");
}

Json AxleModel::ToJson() const {
  return {{"wheel_mass_kg", wheel_mass_kg},
          {"half_body_mass_kg", half_body_mass_kg},
          {"suspension_npm", suspension_npm},
          {"track_npm", track_npm},
          {"body_frequency_hz", BodyFrequencyHz()}};
}

double AxleModel::Ratio(double freq_hz) const {
  const double w2 = std::pow(2 * kPi * freq_hz, 2);
  const double wb2 = suspension_npm / half_body_mass_kg;
  const double wm2 = suspension_npm / wheel_mass_kg;
  const double wt2 = track_npm / wheel_mass_kg;
  if (w2 == wb2) return 0.0;
  const double denom = 1 - w2 / wt2 + (wm2 / wt2) * w2 / (w2 - wb2);
  return 1.0 / std::abs(denom);
}

double AxleModel::BodyFrequencyHz() const {
  return std::sqrt(suspension_npm / half_body_mass_kg) / (2 * kPi);
}

// ---- mid-chord
MidChordResponse::MidChordResponse(double half_base_m) : b_(half_base_m) {}
std::string MidChordResponse::Formula() const {
  return "|H|^2 = (2 sin^2(pi Omega b))^2 (eq 3.6, 3.18)";
}
Json MidChordResponse::Parameters() const { return {{"half_base_m", b_}}; }
double MidChordResponse::MagnitudeSquared(double om) const {
  const double h = 2 * std::pow(std::sin(kPi * om * b_), 2);
  return h * h;
}
double MidChordResponse::RelativeMagnitude(double om) const {
  return std::pow(std::sin(kPi * om * b_), 2);
}
std::vector<double> MidChordResponse::ZerosIn(double lo, double hi) const {
  return Lattice(b_, 0.0, lo, hi);  // k / b
}

// ---- tilt (cross-level)
TiltCrossLevelResponse::TiltCrossLevelResponse(double half_base_m, double gauge_m)
    : b_(half_base_m), gauge_(gauge_m) {}
std::string TiltCrossLevelResponse::Formula() const {
  return "|H|^2 = cos^2(2 pi Omega b) / (2a)^2 (eq 3.13, magnitude abs(cos)/(2a): erratum 5)";
}
Json TiltCrossLevelResponse::Parameters() const { return {{"half_base_m", b_}, {"gauge_m", gauge_}}; }
double TiltCrossLevelResponse::MagnitudeSquared(double om) const {
  return std::pow(std::cos(2 * kPi * om * b_) / gauge_, 2);
}
double TiltCrossLevelResponse::RelativeMagnitude(double om) const {
  return std::abs(std::cos(2 * kPi * om * b_));
}
std::vector<double> TiltCrossLevelResponse::ZerosIn(double lo, double hi) const {
  return Lattice(2 * b_, 0.5, lo, hi);  // (2k+1)/(4b) = (k + 1/2) / (2b)
}

// ---- tilt turned (gradient)
TiltGradientResponse::TiltGradientResponse(double half_base_m) : b_(half_base_m) {}
std::string TiltGradientResponse::Formula() const {
  return "|H|^2 = sin^2(2 pi Omega b) / b^2 (eq 3.16-3.17)";
}
Json TiltGradientResponse::Parameters() const { return {{"half_base_m", b_}}; }
double TiltGradientResponse::MagnitudeSquared(double om) const {
  return std::pow(std::sin(2 * kPi * om * b_) / b_, 2);
}
double TiltGradientResponse::RelativeMagnitude(double om) const {
  return std::abs(std::sin(2 * kPi * om * b_));
}
std::vector<double> TiltGradientResponse::ZerosIn(double lo, double hi) const {
  return Lattice(2 * b_, 0.0, lo, hi);  // k / (2b)
}

// ---- axle accelerometer
AxleAccelerometerResponse::AxleAccelerometerResponse(double speed_mps, std::optional<AxleModel> correction)
    : v_(speed_mps), correction_(correction) {}
std::string AxleAccelerometerResponse::Formula() const {
  return correction_ ? "|H|^2 = (2 pi V Omega)^4 |H_vp(V Omega)|^2 (eq 3.20 in spatial form, H_vp of eq 3.23)"
                     : "|H|^2 = (2 pi V Omega)^4 (eq 3.20 in spatial form; axle assumed to follow the rail, "
                       "no vehicle correction)";
}
Json AxleAccelerometerResponse::Parameters() const {
  Json j{{"speed_mps", v_}, {"vehicle_correction", correction_.has_value()}};
  if (correction_) j["axle_model"] = correction_->ToJson();
  return j;
}
double AxleAccelerometerResponse::MagnitudeSquared(double om) const {
  const double g = std::pow(2 * kPi * v_ * om, 4);
  if (!correction_) return g;
  return g * std::pow(correction_->Ratio(v_ * om), 2);
}
double AxleAccelerometerResponse::RelativeMagnitude(double om) const {
  return correction_ ? correction_->Ratio(v_ * om) : 1.0;
}
std::vector<double> AxleAccelerometerResponse::ZerosIn(double lo, double hi) const {
  std::vector<double> z;
  if (lo <= 0 && hi >= 0) z.push_back(0.0);
  if (correction_) {
    const double zb = correction_->BodyFrequencyHz() / v_;
    if (zb >= lo && zb <= hi) z.push_back(zb);
  }
  return z;
}

std::unique_ptr<Response> MakeResponse(const Channel& channel, const SurveyInfo& survey,
                                       const std::optional<AxleModel>& correction, const std::string& file) {
  const std::string who = "channel \"" + channel.name + "\": ";
  if (!InstrumentMeasures(channel.instrument, channel.quantity)) {
    throw InputError({.file = file, .field = "channel.instrument"},
                     who + "instrument " + std::string(InstrumentName(channel.instrument)) + " cannot measure " +
                         std::string(QuantityName(channel.quantity)) + "; it measures " +
                         QuantitiesMeasuredBy(channel.instrument));
  }
  auto half_base = [&]() {
    if (!channel.half_base_m || !std::isfinite(*channel.half_base_m) || !(*channel.half_base_m > 0)) {
      throw InputError({.file = file, .field = "channel.half_base_m"},
                       who + "expected the measuring vehicle's half-base b > 0 m for the " +
                           std::string(InstrumentName(channel.instrument)) + " instrument");
    }
    return *channel.half_base_m;
  };
  switch (channel.instrument) {
    case Instrument::kMidChord:
      return std::make_unique<MidChordResponse>(half_base());
    case Instrument::kTilt: {
      const double b = half_base();
      if (!std::isfinite(survey.gauge_m) || !(survey.gauge_m > 0)) {
        throw InputError({.file = file, .field = "survey.gauge_m"},
                         who + "expected the track gauge 2a > 0 m (tilt reads (z_l - z_r)/2a)");
      }
      return std::make_unique<TiltCrossLevelResponse>(b, survey.gauge_m);
    }
    case Instrument::kGradient:
      return std::make_unique<TiltGradientResponse>(half_base());
    case Instrument::kAxleAccelerometer: {
      if (!channel.speed_mps || !std::isfinite(*channel.speed_mps) || !(*channel.speed_mps > 0)) {
        throw InputError({.file = file, .field = "channel.speed_mps"},
                         who + "expected the vehicle speed V > 0 m/s for the axle accelerometer (eq 3.20)");
      }
      if (correction) correction->Validate();
      return std::make_unique<AxleAccelerometerResponse>(*channel.speed_mps, correction);
    }
    case Instrument::kDirect:
      return std::make_unique<DirectResponse>();
  }
  throw std::logic_error("MakeResponse: unknown instrument");
}

}  // namespace trackride::inversion
