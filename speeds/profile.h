// A speed profile along the road (docs/speeds.md, "Sections"): each section's permissible speed
// per class, the road's line speed under a stated rule, the local restrictions an engineer posts
// boards for (merged with the kinematic exceedances located by chainage), and the sections
// ranked by the speed their roughness costs.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/channel.h"
#include "speeds/search.h"

namespace trackride::speeds {

// One section's fit and speeds.
struct SectionSpeeds {
  NamedSection section;            // name and chainage [from_m, to_m)
  std::string fits_file;           // the section's fits.json, relative to the run's folder
  std::vector<Roughness> inputs;   // the section's roughness (fitted A, 95 % interval, verdict)
  std::string gap;                 // why the section has no fit (too short to fit, ...); empty if fitted
  std::vector<ClassResult> classes;  // one per class of the road, in its order (empty with a gap)
};

// A stretch where a class must run below the line speed, or cannot run at all.
struct Restriction {
  std::string kind;                 // "section" | "kinematic" | "not fitted"
  double from_m = 0, to_m = 0;      // extent (chainage)
  std::optional<double> speed_mph;  // the speed to post; none: the class may not run there
  std::string governing;            // the criterion, check and band that set it
  std::vector<std::string> sections;  // the sections it spans
};

// What a section's roughness costs a class.
struct RepairItem {
  std::string section;
  double from_m = 0, to_m = 0;
  double section_mph = 0;          // its permissible speed as surveyed (0: none)
  double line_gain_mph = 0;        // line speed with it at the road's median roughness, less as surveyed
  double local_gain_mph = 0;       // its own speed at the median roughness (capped at the line speed), less as surveyed
};

struct ClassProfile {
  std::optional<double> line_speed_mph;  // none: no section has a speed
  std::string line_rule;                  // the rule, in words, with the train length
  std::optional<double> median_mph;      // the class's speed at the road's median roughness
  std::vector<Restriction> restrictions;  // by chainage
  std::vector<RepairItem> repair;         // largest gain first; only sections that cost speed
};

// A section's permissible speed for class `k` as the profile uses it: its conservative speed,
// 0 where it has none (fails at walking pace, a missing input); nullopt for a section not fitted.
std::optional<double> SectionSpeed(const SectionSpeeds& s, std::size_t k);

// The line speed of speeds along chainage (nullopt entries are sections without a fit, which
// neither set it nor split it): the lowest, over every run of consecutive sections at least
// `train_m` long, of the highest section speed in the run -- the highest speed below which no
// stretch as long as a train lies. A road shorter than a train: the lowest section speed.
std::optional<double> LineSpeed(const std::vector<SectionSpeeds>& sections, const std::vector<std::optional<double>>& v,
                                double train_m);

// The profile of class `k`: `whole` is its whole-road result (for the kinematic exceedances),
// `median_mph` its speed at the road's median roughness (nullopt: no repair ranking).
ClassProfile BuildProfile(std::size_t k, const ClassResult& whole, const std::vector<SectionSpeeds>& sections,
                          std::optional<double> median_mph, double train_m);

// The roughness at the middle of the fitted sections' conservative A, per quantity: for each
// quantity, the section input whose conservative A is the median (the lower middle of an even
// count). Empty if no section was fitted.
std::vector<Roughness> MedianRoughness(const std::vector<SectionSpeeds>& sections);

}  // namespace trackride::speeds
