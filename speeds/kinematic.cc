#include "speeds/kinematic.h"

#include <cmath>
#include <functional>

#include "core/artefact.h"
#include "speeds/criteria.h"

namespace trackride::speeds {
namespace {

// Linear interpolation of a segment's values at x [m] (x within the segment).
double At(const Segment& s, double spacing, double x) {
  const double t = (x - s.start_m) / spacing;
  const auto i = static_cast<std::size_t>(std::floor(t));
  if (i + 1 >= s.values.size()) return s.values.back();
  const double f = t - static_cast<double>(i);
  return s.values[i] + f * (s.values[i + 1] - s.values[i]);
}

// Scans every sample x of every segment with a window [x, x + span] inside the segment, the
// rate at x given by `rate(segment, x)`; collects the stretches over `limit`.
void Scan(const Channel& c, double span, double limit, const std::function<double(const Segment&, double)>& rate,
          KinematicResult& r) {
  bool any = false;
  for (const Segment& s : c.segments) {
    const double end = s.start_m + c.spacing_m * static_cast<double>(s.values.size() - 1);
    std::optional<Exceedance> open;
    for (std::size_t i = 0; i < s.values.size(); ++i) {
      const double x = s.start_m + c.spacing_m * static_cast<double>(i);
      if (x + span > end + 1e-9 * c.spacing_m) break;
      const double v = rate(s, x);
      any = true;
      if (v > r.max_rad_per_m) {
        r.max_rad_per_m = v;
        r.max_at_m = x;
      }
      if (v > limit) {
        if (!open) open = Exceedance{.from_m = x, .to_m = x + span, .peak_at_m = x, .peak_rad_per_m = v};
        open->to_m = x + span;
        if (v > open->peak_rad_per_m) {
          open->peak_rad_per_m = v;
          open->peak_at_m = x;
        }
      } else if (open) {
        open->ratio = open->peak_rad_per_m / limit;
        r.exceedances.push_back(*open);
        open.reset();
      }
    }
    if (open) {
      open->ratio = open->peak_rad_per_m / limit;
      r.exceedances.push_back(*open);
    }
  }
  r.checked = any;
  if (!any) r.note += (r.note.empty() ? "" : "; ") + std::string("no segment is longer than the window");
}

}  // namespace

KinematicResult ScanTwist(const Channel& c, double gauge_m, double wheelbase_m, double limit) {
  KinematicResult r;
  r.kind = KinematicKind::kTwist;
  r.channel = c.name;
  r.base_m = wheelbase_m;
  r.limit_rad_per_m = limit;
  if (c.quantity != Quantity::kCrossLevel || (c.instrument != Instrument::kTilt && c.instrument != Instrument::kDirect)) {
    r.note = "not a cross-level record of a tilt transducer or a direct measurement";
    return r;
  }
  // phi = (z_l - z_r) / 2a: a direct record holds the height difference, a tilt record the angle.
  const double to_angle = c.instrument == Instrument::kDirect ? 1 / gauge_m : 1;
  r.note = c.instrument == Instrument::kTilt
               ? "from the tilt transducer's angle, the mean of phi at +-b of its own base (b = " +
                     FormatFixed(c.half_base_m.value_or(0), 3) +
                     " m): twists shorter than that base are smoothed, so a short one may be missed"
               : "from the cross-level height / gauge";
  Scan(c, wheelbase_m, limit,
       [&](const Segment& s, double x) {
         return std::abs(At(s, c.spacing_m, x + wheelbase_m) - At(s, c.spacing_m, x)) * to_angle / wheelbase_m;
       },
       r);
  return r;
}

KinematicResult ScanGradientChange(const Channel& c, double overhang_m, double limit) {
  KinematicResult r;
  r.kind = KinematicKind::kGradientChange;
  r.channel = c.name;
  r.base_m = overhang_m;
  r.limit_rad_per_m = limit;
  if (c.quantity != Quantity::kVerticalProfile) {
    r.note = "not a vertical-profile record";
    return r;
  }
  switch (c.instrument) {
    case Instrument::kGradient:
      r.note = "from the gradient transducer's angle (over its own base 2b = " +
               FormatFixed(2 * c.half_base_m.value_or(0), 3) + " m)";
      Scan(c, overhang_m, limit,
           [&](const Segment& s, double x) {
             return std::abs(At(s, c.spacing_m, x + overhang_m) - At(s, c.spacing_m, x)) / overhang_m;
           },
           r);
      return r;
    case Instrument::kDirect:
      r.note = "from the profile's second difference over +-c";
      Scan(c, 2 * overhang_m, limit,
           [&](const Segment& s, double x) {
             const double z0 = At(s, c.spacing_m, x), z1 = At(s, c.spacing_m, x + overhang_m),
                          z2 = At(s, c.spacing_m, x + 2 * overhang_m);
             return std::abs(z2 - 2 * z1 + z0) / (overhang_m * overhang_m);
           },
           r);
      return r;
    case Instrument::kMidChord: {
      const double b = c.half_base_m.value_or(0);
      if (!(b > 0)) {
        r.note = "a mid-chord record without its half base";
        return r;
      }
      // v = z(x) - [z(x+b) + z(x-b)]/2 = -(b^2/2) z'' for wavelengths long against b.
      r.note = "from the mid-chord versine as curvature 2v/b^2 over the chord's own base (b = " +
               FormatFixed(b, 3) + " m), not over the overhang";
      Scan(c, 0, limit, [&](const Segment& s, double x) { return std::abs(At(s, c.spacing_m, x)) * 2 / (b * b); }, r);
      return r;
    }
    default:
      r.note = "an axle-accelerometer record does not give the track's gradient";
      return r;
  }
}

Json KinematicResult::ToJson() const {
  Json ex = Json::array();
  for (const Exceedance& e : exceedances) {
    ex.push_back({{"from_m", e.from_m}, {"to_m", e.to_m}, {"peak_at_m", e.peak_at_m},
                  {"peak_rad_per_m", e.peak_rad_per_m}, {"peak_m_per_degree", MetresPerDegree(e.peak_rad_per_m)},
                  {"ratio_to_limit", e.ratio}});
  }
  Json j{{"criterion", std::string(kKinematicKindNames.Name(kind))},
         {"channel", channel},
         {"checked", checked},
         {"base_m", base_m},
         {"limit_rad_per_m", limit_rad_per_m},
         {"limit_m_per_degree", MetresPerDegree(limit_rad_per_m)}};
  if (checked) {
    j["max_rad_per_m"] = max_rad_per_m;
    j["max_at_m"] = max_at_m;
    j["exceedances"] = ex;
  }
  j["note"] = note;
  return j;
}

std::string KinematicResult::Summary() const {
  const std::string what = kind == KinematicKind::kTwist ? "twist" : "change of gradient";
  const std::string limit =
      "limit 1 deg in " + FormatFixed(MetresPerDegree(limit_rad_per_m), 2) + " m";
  if (!checked) return what + " not checked on " + channel + ": " + note;
  if (exceedances.empty()) {
    return what + " within the limit on " + channel + " (worst 1 deg in " +
           (max_rad_per_m > 0 ? FormatFixed(MetresPerDegree(max_rad_per_m), 2) + " m"
                              : std::string("never")) +
           ", " + limit + ")";
  }
  const Exceedance* worst = &exceedances.front();
  for (const Exceedance& e : exceedances) {
    if (e.ratio > worst->ratio) worst = &e;
  }
  const std::size_t n = exceedances.size();
  return what + " over the limit on " + channel + " along " + std::to_string(n) +
         (n == 1 ? " stretch" : " stretches") + "; worst 1 deg in " +
         FormatFixed(MetresPerDegree(worst->peak_rad_per_m), 2) + " m between " +
         FormatFixed(worst->peak_at_m, 1) + " and " + FormatFixed(worst->peak_at_m + base_m, 1) +
         " m (" + limit + ", " + FormatFixed(worst->ratio, 2) + " x the limit)";
}

}  // namespace trackride::speeds
