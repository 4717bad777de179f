// Kinematic limits scanned along a survey record (thesis §4.3.8, eq 4.30-4.34): no dynamics,
// only whether a vehicle too stiff to follow the track would lift a wheel by its flange depth.
#pragma once

#include <string>
#include <vector>

#include "core/artefact.h"
#include "core/channel.h"
#include "core/enum_names.h"

namespace trackride::speeds {

enum class KinematicKind { kTwist, kGradientChange };
inline constexpr auto kKinematicKindNames = MakeEnumNames<KinematicKind>(
    {{KinematicKind::kTwist, "twist"}, {KinematicKind::kGradientChange, "gradient_change"}});

// A stretch of the record over the limit.
struct Exceedance {
  double from_m = 0, to_m = 0;  // chainage of the stretch (windows over the limit, with their base)
  double peak_at_m = 0;         // start of the window with the highest rate (it spans base_m)
  double peak_rad_per_m = 0;
  double ratio = 0;             // peak / limit
};

struct KinematicResult {
  KinematicKind kind = KinematicKind::kTwist;
  std::string channel;          // the record scanned
  bool checked = false;         // false: `note` says why not
  double base_m = 0;            // window: the wheelbase 2b (twist) or the overhang c (gradient)
  double limit_rad_per_m = 0;
  double max_rad_per_m = 0;     // the highest rate found
  double max_at_m = 0;
  std::vector<Exceedance> exceedances;
  std::string note;             // how the rate was formed, caveats (instrument smoothing)

  bool exceeded() const { return !exceedances.empty(); }
  Json ToJson() const;
  // "twist over the limit on CHANNEL along 1 stretch; worst 1 deg in 0.9 m between 123.4 and
  // 124.8 m (limit 1 deg in 1.33 m, 1.48 x the limit)", or "... within the limit ...".
  std::string Summary() const;
};

// Twist: rate |phi(x + 2b) - phi(x)| / 2b of the cross-level angle phi = (z_l - z_r) / 2a
// against h / (4ab) (eq 4.30-4.31), within each segment of a cross-level record (tilt: the
// transducer's angle; direct: cross-level height / gauge). Rates between samples by linear
// interpolation. A record of another quantity or instrument gives checked = false.
KinematicResult ScanTwist(const Channel& c, double gauge_m, double wheelbase_m, double limit_rad_per_m);

// Change of gradient: rate |theta(x + c) - theta(x)| / c against z_c / (2c^2) (eq 4.33-4.34)
// within each segment of a vertical-profile record: a gradient record (tilt transducer turned)
// directly; a direct profile by the second difference |z(x + c) - 2 z(x) + z(x - c)| / c^2; a
// mid-chord record by its curvature 2 v / b^2 over its own base (noted). An axle
// accelerometer record gives checked = false.
KinematicResult ScanGradientChange(const Channel& c, double overhang_m, double limit_rad_per_m);

}  // namespace trackride::speeds
