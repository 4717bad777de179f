#include "speeds/criteria.h"

#include <charconv>
#include <cmath>

#include "core/error.h"
#include "core/toml_reader.h"
#include "core/units.h"

namespace trackride::speeds {
namespace {

namespace fs = std::filesystem;

RideBoundary ReadBoundary(const TomlTable& top, const std::string& key, std::size_t exposures) {
  const TomlTable t = top.Table(key, {"reference_mps2", "shape"});
  RideBoundary b;
  b.reference_mps2 = t.NumberList("reference_mps2", 1e-3, 100, "rms acceleration in m/s^2");
  if (b.reference_mps2.size() != exposures) {
    throw t.Error("reference_mps2", "expected one level per exposure (" + std::to_string(exposures) + "), got " +
                                        std::to_string(b.reference_mps2.size()));
  }
  for (std::size_t i = 1; i < b.reference_mps2.size(); ++i) {
    if (!(b.reference_mps2[i] > b.reference_mps2[i - 1])) {
      throw t.Error("reference_mps2", "expected levels that rise as the exposure shortens (exposures are listed longest first)");
    }
  }
  int k = 0;
  for (const toml::table* piece : t.Tables("shape", true)) {
    const TomlTable p(*piece, t.file(), t.prefix() + "shape[" + std::to_string(k++) + "].",
                      {"from_hz", "to_hz", "reference_hz", "exponent"});
    ShapePiece s{.from_hz = p.Number("from_hz", 0.1, 1000, "frequency in Hz"),
                 .to_hz = p.Number("to_hz", 0.1, 1000, "frequency in Hz"),
                 .reference_hz = p.Number("reference_hz", 0.1, 1000, "frequency in Hz"),
                 .exponent = p.Number("exponent", -4, 4, "exponent")};
    if (!(s.to_hz > s.from_hz)) throw p.Error("to_hz", "expected to_hz > from_hz");
    if (!b.shape.empty() && std::abs(s.from_hz - b.shape.back().to_hz) > 1e-12) {
      throw p.Error("from_hz", "expected the pieces to be contiguous: from_hz = the previous piece's to_hz (" +
                                   FormatDouble(b.shape.back().to_hz) + ")");
    }
    b.shape.push_back(s);
  }
  // The boundary must be continuous: a step would make a band's limit depend on rounding.
  for (std::size_t i = 1; i < b.shape.size(); ++i) {
    const auto at = [](const ShapePiece& s, double f) { return std::pow(f / s.reference_hz, s.exponent); };
    const double f = b.shape[i].from_hz;
    if (std::abs(at(b.shape[i - 1], f) / at(b.shape[i], f) - 1) > 1e-9) {
      throw t.Error("shape", "expected a continuous boundary; it jumps at " + FormatDouble(f) + " Hz");
    }
  }
  return b;
}

RideCriteria ReadRide(const fs::path& path, const std::string& display) {
  const toml::table doc = ParseTomlFile(path, display);
  const TomlTable top(doc, display, "", {"criterion", "z", "xy"});
  const TomlTable c = top.Table("criterion", {"name", "source", "caveat", "exposures"});
  RideCriteria r;
  r.file = display;
  r.name = c.String("name");
  r.source = c.String("source");
  r.caveat = c.String("caveat");
  for (const std::string& e : c.StringList("exposures")) {
    r.exposures.push_back(ParseExposure(e, c.prefix() + "exposures"));
    if (r.exposures.size() > 1 && !(r.exposures.back().minutes < r.exposures[r.exposures.size() - 2].minutes)) {
      throw c.Error("exposures", "expected exposures listed longest first, each once");
    }
  }
  r.z = ReadBoundary(top, "z", r.exposures.size());
  r.xy = ReadBoundary(top, "xy", r.exposures.size());
  return r;
}

void ReadDerailment(const fs::path& path, const std::string& display, WheelClimbCriteria& wc,
                    WheelLiftCriteria& wl) {
  const toml::table doc = ParseTomlFile(path, display);
  const TomlTable top(doc, display, "", {"wheel_climb", "wheel_lift"});
  const TomlTable c = top.Table("wheel_climb", {"flange_angle_deg", "friction", "margin", "round_significant", "impulse"});
  wc.flange_angle_deg = c.Number("flange_angle_deg", 45, 89, "flange contact angle in degrees");
  wc.friction = c.Number("friction", 0, 1, "coefficient of friction");
  wc.margin = c.Number("margin", 0.1, 1, "fraction of the limit used");
  wc.round_significant = static_cast<int>(c.Integer("round_significant", 0, 6));
  const TomlTable i = c.Table("impulse", {"gyration_over_gauge", "wheelset_weight_n", "wheel_load_n", "flange_depth_m"});
  wc.impulse.gyration_over_gauge = i.Number("gyration_over_gauge", 0.1, 10, "K_w / 2a");
  wc.impulse.wheelset_weight_n = i.Number("wheelset_weight_n", 1, 1e6, "weight in N");
  wc.impulse.wheel_load_n = i.Number("wheel_load_n", 1, 1e6, "wheel load in N");
  wc.impulse.flange_depth_m = i.Number("flange_depth_m", 0.001, 0.1, "flange depth in m");
  const double delta = wc.flange_angle_deg * kPi / 180;
  if (!(std::tan(delta) > wc.friction)) {
    throw c.Error("friction", "expected tan(flange angle) > friction: Nadal's ratio would not be positive");
  }
  wc.nadal_ratio = NadalRatio(delta, wc.friction);
  wc.steady_exact = wc.margin * wc.nadal_ratio;
  wc.steady_limit = RoundSignificant(wc.steady_exact, wc.round_significant);
  wc.impulse_exact_s = wc.margin * ImpulseCoefficient_s(wc.nadal_ratio, wc.impulse);
  wc.impulse_limit_s = RoundSignificant(wc.impulse_exact_s, wc.round_significant);

  const TomlTable l = top.Table("wheel_lift", {"ratio_at_lift", "margin"});
  wl.ratio_at_lift = l.Number("ratio_at_lift", 0.1, 1, "Delta P / P at which the wheel lifts");
  wl.margin = l.Number("margin", 0.1, 1, "fraction of the limit used");
  wl.limit = wl.ratio_at_lift * wl.margin;
}

KinematicCriteria ReadKinematic(const fs::path& path, const std::string& display) {
  const toml::table doc = ParseTomlFile(path, display);
  const TomlTable top(doc, display, "", {"kinematic"});
  const TomlTable k = top.Table("kinematic", {"twist_margin", "gradient_change_margin"});
  return {.twist_margin = k.Number("twist_margin", 0.1, 1, "fraction of the geometric limit used"),
          .gradient_change_margin = k.Number("gradient_change_margin", 0.1, 1, "fraction of the geometric limit used")};
}

}  // namespace

Exposure ParseExposure(const std::string& text, const std::string& field) {
  const auto space = text.find(' ');
  double value = 0;
  const std::string number = text.substr(0, space);
  const auto [end, ec] = std::from_chars(number.data(), number.data() + number.size(), value);
  const std::string unit = space == std::string::npos ? "" : text.substr(space + 1);
  if (ec != std::errc() || end != number.data() + number.size() || !(value > 0) || !std::isfinite(value) ||
      (unit != "h" && unit != "min")) {
    throw ValueError(field,
                     "expected an exposure such as \"1 h\" or \"25 min\", got \"" + text + "\"");
  }
  return {.label = text, .minutes = unit == "h" ? 60 * value : value};
}

std::size_t RideCriteria::ExposureIndex(const Exposure& e, const std::string& field) const {
  std::string list;
  for (std::size_t i = 0; i < exposures.size(); ++i) {
    if (std::abs(exposures[i].minutes - e.minutes) < 1e-9) return i;
    list += (list.empty() ? "" : ", ") + exposures[i].label;
  }
  throw ValueError(field, "exposure \"" + e.label + "\" is not tabulated in " + file +
                              "; expected one of " + list);
}

double RideCriteria::Limit(RideAxis axis, const Exposure& exposure, double f, const std::string& field) const {
  const RideBoundary& b = axis == RideAxis::kZ ? z : xy;
  const double ref = b.reference_mps2[ExposureIndex(exposure, field)];
  for (const ShapePiece& s : b.shape) {
    if (f >= s.from_hz && f <= s.to_hz) return ref * std::pow(f / s.reference_hz, s.exponent);
  }
  throw ValueError(field, "band " + FormatDouble(f) + " Hz lies outside the boundary of " + file +
                              " (" + FormatDouble(b.shape.front().from_hz) + " to " +
                              FormatDouble(b.shape.back().to_hz) + " Hz)");
}

double NadalRatio(double d, double mu) { return (std::tan(d) - mu) / (1 + mu * std::tan(d)); }

double ImpulseCoefficient_s(double nadal, const ImpulseParameters& p) {
  return nadal * (kPi / 2) * p.gyration_over_gauge *
         std::sqrt(p.wheelset_weight_n * p.flange_depth_m / (p.wheel_load_n * kStandardGravity_mps2));
}

double RoundSignificant(double x, int figures) {
  if (figures <= 0 || x == 0 || !std::isfinite(x)) return x;
  const double scale = std::pow(10.0, figures - 1 - static_cast<int>(std::floor(std::log10(std::abs(x)))));
  return std::round(x * scale) / scale;
}

double WheelClimbCriteria::LimitAt(double f) const {
  const double t1 = 1 / (2 * f);  // eq 4.26
  return std::max(steady_limit, impulse_limit_s / t1);
}

double TwistLimit_rad_per_m(double h, double gauge, double wheelbase, double margin) {
  const double a = gauge / 2, b = wheelbase / 2;
  return margin * h / (4 * a * b);
}

double GradientChangeLimit_rad_per_m(double zc, double c, double margin) { return margin * zc / (c * c); }

double MetresPerDegree(double rate) { return (kPi / 180) / rate; }

CriteriaSet LoadCriteria(const fs::path& dir) {
  CriteriaSet s;
  const auto file = [&](const char* name) {
    const fs::path p = dir / name;
    const std::string display = "criteria/" + std::string(name);
    s.files.push_back({display, Sha256File(p)});
    return std::make_pair(p, display);
  };
  {
    const auto [p, d] = file("iso2631_fdp.toml");
    s.ride = ReadRide(p, d);
  }
  {
    const auto [p, d] = file("derailment.toml");
    ReadDerailment(p, d, s.wheel_climb, s.wheel_lift);
  }
  {
    const auto [p, d] = file("kinematic.toml");
    s.kinematic = ReadKinematic(p, d);
  }
  return s;
}

Json CriteriaSet::ToJson() const {
  Json exposures = Json::array();
  for (const Exposure& e : ride.exposures) exposures.push_back(e.label);
  const auto boundary = [&](const RideBoundary& b) {
    Json shape = Json::array();
    for (const ShapePiece& p : b.shape) {
      shape.push_back({{"from_hz", p.from_hz}, {"to_hz", p.to_hz}, {"reference_hz", p.reference_hz},
                       {"exponent", p.exponent}});
    }
    return Json{{"reference_mps2", b.reference_mps2}, {"shape", shape}};
  };
  const WheelClimbCriteria& w = wheel_climb;
  return Json{
      {"ride",
       {{"file", ride.file}, {"name", ride.name}, {"source", ride.source}, {"caveat", ride.caveat},
        {"exposures", exposures}, {"z", boundary(ride.z)}, {"xy", boundary(ride.xy)},
        {"method", "a_rms in each one-third-octave band (eq 4.1) against the boundary at the band's nominal centre"}}},
      {"wheel_climb",
       {{"flange_angle_deg", w.flange_angle_deg}, {"friction", w.friction}, {"margin", w.margin},
        {"nadal_ratio", w.nadal_ratio}, {"steady_limit_exact", w.steady_exact}, {"steady_limit", w.steady_limit},
        {"impulse_limit_exact_s", w.impulse_exact_s}, {"impulse_limit_s", w.impulse_limit_s},
        {"round_significant", w.round_significant},
        {"impulse_parameters",
         {{"gyration_over_gauge", w.impulse.gyration_over_gauge}, {"wheelset_weight_n", w.impulse.wheelset_weight_n},
          {"wheel_load_n", w.impulse.wheel_load_n}, {"flange_depth_m", w.impulse.flange_depth_m}}},
        {"method", "Q/P = sqrt(2) m a_rms / P over all bands (eq 4.24-4.25) against max(steady, impulse/t1), "
                   "t1 = 1/(2 f) at the band of largest rms (eq 4.20, 4.23, 4.26)"}}},
      {"wheel_lift",
       {{"ratio_at_lift", wheel_lift.ratio_at_lift}, {"margin", wheel_lift.margin}, {"limit", wheel_lift.limit},
        {"method", "Delta P / P = sqrt(2) m_e a_rms / P over all bands (eq 4.29) against the limit (eq 4.28)"}}},
      {"kinematic",
       {{"twist_margin", kinematic.twist_margin}, {"gradient_change_margin", kinematic.gradient_change_margin},
        {"method", "twist |phi(x + 2b) - phi(x)| / 2b <= h/(4ab) (eq 4.30-4.31); change of gradient "
                   "|theta(x + c) - theta(x)| / c <= z_c/(2c^2) (eq 4.33-4.34)"}}}};
}

}  // namespace trackride::speeds
