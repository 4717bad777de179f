// The tables of trackride run (docs/nightly.md): from the state of every survey run, one row
// per colliery, road and vehicle class from the latest survey of the road, its change since the
// previous survey, and the road's roughness trend. Built from the state alone, so the same state
// gives the same bytes whichever run (or merge of shards) wrote it.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "core/artefact.h"

namespace trackride::pipeline {

// What a run's state keeps of a processed survey (its folder as `trackride process` wrote it):
// the survey, each class's permissible speed with what governs it and its flags (speeds.json),
// the A_max curve of the governing check, and each fitted roughness with its interval
// (4-fit/fits.json), given parsed; `speeds_file` names speeds.json in errors. Throws InputError
// if those files are not trackride's.
Json RunResultOf(const Json& speeds, const Json& fits, const std::string& speeds_file);

// A straight line y = a + rate (t - t0) fitted by weighted least squares to points with known
// standard deviations; the rate's standard error from the weights, scaled by sqrt(chi2 / dof)
// where the scatter exceeds the stated deviations (dof = points - 2 > 0), and then its 95 %
// interval from Student's t with dof degrees of freedom (else the normal 1.96).
struct RateFit {
  std::size_t points = 0;
  double t0 = 0;  // the weighted mean of t
  double intercept = 0, rate = 0, rate_se = 0;
  std::array<double, 2> rate_ci95{0, 0};
  double chi2 = 0;
  bool significant = false;  // the interval excludes 0
};
// Needs >= 2 points with distinct t and every sd > 0; nullopt otherwise.
std::optional<RateFit> FitRate(const std::vector<double>& t, const std::vector<double>& y, const std::vector<double>& sd);

// "YYYY-MM-DD" as years (1983-10-04 -> 1983.756...: days since 1970-01-01 / 365.25 + 1970), and back.
std::optional<double> DecimalYear(const std::string& date);
std::string DateOfDecimalYear(double year);

struct RoadTables {
  std::string csv, json, md;
  Json roads;  // what roads.json holds
};

// `runs`: the state's runs (each with id, path, status, survey, result, error), in id order.
RoadTables BuildRoadTables(const Json& runs, const std::vector<double>& posted_limits_mph);

}  // namespace trackride::pipeline
