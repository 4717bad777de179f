#include "speeds/profile.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "speeds/table.h"

namespace trackride::speeds {
namespace {

constexpr double kSpeedTolMph = 1e-9;  // speeds equal to the search's resolution are equal

}  // namespace

std::optional<double> SectionSpeed(const SectionSpeeds& s, std::size_t k) {
  if (!s.gap.empty() || k >= s.classes.size()) return std::nullopt;
  return s.classes[k].permissible_mph.value_or(0.0);
}

std::optional<double> LineSpeed(const std::vector<SectionSpeeds>& sections, const std::vector<std::optional<double>>& v,
                                double train_m) {
  std::vector<std::size_t> fitted;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (v[i]) fitted.push_back(i);
  }
  if (fitted.empty()) return std::nullopt;
  std::optional<double> line;
  for (std::size_t a = 0; a < fitted.size(); ++a) {
    double highest = 0;
    for (std::size_t b = a; b < fitted.size(); ++b) {
      highest = std::max(highest, *v[fitted[b]]);
      if (sections[fitted[b]].section.to_m - sections[fitted[a]].section.from_m >= train_m) {
        line = std::min(line.value_or(highest), highest);
        break;  // longer runs only raise the highest
      }
    }
  }
  if (line) return line;
  double lowest = *v[fitted.front()];
  for (std::size_t i : fitted) lowest = std::min(lowest, *v[i]);
  return lowest;
}

ClassProfile BuildProfile(std::size_t k, const ClassResult& whole, const std::vector<SectionSpeeds>& sections,
                          std::optional<double> median_mph, double train_m) {
  ClassProfile p;
  p.median_mph = median_mph;
  p.line_rule = "the lowest, over every run of consecutive sections at least " + HumanNumber(train_m) +
                " m long (a train), of the highest section speed in the run: no stretch as long as a train "
                "lies below it (a road shorter than a train: the lowest section speed)";
  std::vector<std::optional<double>> v;
  for (const SectionSpeeds& s : sections) v.push_back(SectionSpeed(s, k));
  p.line_speed_mph = LineSpeed(sections, v, train_m);

  // Runs of consecutive sections below the line speed, and sections without a fit.
  for (std::size_t i = 0; i < sections.size();) {
    const SectionSpeeds& s = sections[i];
    if (!v[i]) {
      p.restrictions.push_back({.kind = "not fitted", .from_m = s.section.from_m, .to_m = s.section.to_m,
                                .speed_mph = std::nullopt, .governing = s.gap, .sections = {s.section.name}});
      ++i;
      continue;
    }
    if (!(p.line_speed_mph && *v[i] < *p.line_speed_mph - kSpeedTolMph)) {
      ++i;
      continue;
    }
    Restriction r{.kind = "section", .from_m = s.section.from_m, .to_m = s.section.to_m};
    std::size_t lowest = i;
    for (; i < sections.size() && v[i] && *v[i] < *p.line_speed_mph - kSpeedTolMph; ++i) {
      r.to_m = std::max(r.to_m, sections[i].section.to_m);
      r.sections.push_back(sections[i].section.name);
      if (*v[i] < *v[lowest]) lowest = i;
    }
    const ClassResult& c = sections[lowest].classes[k];
    r.speed_mph = c.permissible_mph;
    r.governing = c.gap.empty() ? GoverningText(c) : c.gap;
    p.restrictions.push_back(std::move(r));
  }
  for (const KinematicResult& kin : whole.kinematic) {
    for (const Exceedance& e : kin.exceedances) {
      Restriction r{.kind = "kinematic",
                    .from_m = e.from_m,
                    .to_m = e.to_m,
                    .speed_mph = std::nullopt,
                    .governing = std::string(kKinematicKindNames.Name(kin.kind)) + " on " +
                                 kin.channel + ", " + HumanNumber(e.ratio) + " x the limit at " +
                                 HumanNumber(e.peak_at_m) + " m"};
      for (const SectionSpeeds& s : sections) {
        if (s.section.from_m < e.to_m && e.from_m < s.section.to_m) r.sections.push_back(s.section.name);
      }
      p.restrictions.push_back(std::move(r));
    }
  }
  std::stable_sort(p.restrictions.begin(), p.restrictions.end(),
                   [](const Restriction& a, const Restriction& b) { return a.from_m < b.from_m; });

  // Where to repair: each section in turn at the median roughness.
  if (median_mph && p.line_speed_mph) {
    for (std::size_t i = 0; i < sections.size(); ++i) {
      if (!v[i]) continue;
      std::vector<std::optional<double>> w = v;
      w[i] = *median_mph;
      RepairItem r{.section = sections[i].section.name, .from_m = sections[i].section.from_m,
                   .to_m = sections[i].section.to_m, .section_mph = *v[i]};
      r.line_gain_mph = std::max(0.0, *LineSpeed(sections, w, train_m) - *p.line_speed_mph);
      r.local_gain_mph = std::max(0.0, std::min(*median_mph, *p.line_speed_mph + r.line_gain_mph) - *v[i]);
      if (r.line_gain_mph > kSpeedTolMph || r.local_gain_mph > kSpeedTolMph) p.repair.push_back(r);
    }
    std::stable_sort(p.repair.begin(), p.repair.end(), [](const RepairItem& a, const RepairItem& b) {
      if (std::abs(a.line_gain_mph - b.line_gain_mph) > kSpeedTolMph) return a.line_gain_mph > b.line_gain_mph;
      return a.local_gain_mph > b.local_gain_mph;
    });
  }
  return p;
}

std::vector<Roughness> MedianRoughness(const std::vector<SectionSpeeds>& sections) {
  std::map<Quantity, std::vector<const Roughness*>> by;
  for (const SectionSpeeds& s : sections) {
    if (!s.gap.empty()) continue;
    for (const Roughness& r : s.inputs) {
      if (!r.upper.empty()) by[r.fitted.quantity].push_back(&r);
    }
  }
  std::vector<Roughness> out;
  for (auto& [q, list] : by) {
    std::sort(list.begin(), list.end(),
              [](const Roughness* a, const Roughness* b) { return a->upper.front().a < b->upper.front().a; });
    Roughness m = *list[(list.size() - 1) / 2];
    m.source = "median of the sections' " + std::string(QuantityName(q)) + " (" + m.source + ")";
    out.push_back(std::move(m));
  }
  return out;
}

}  // namespace trackride::speeds
