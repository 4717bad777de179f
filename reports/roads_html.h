// roads.html of trackride run: the per-road table and, for every road with several surveys, its
// fitted roughness A (with the 95 % interval and the trend) and each class's permissible speed
// against the survey date. One self-contained page, drawn by the report's own script and the
// inlined Chart.js (assets.h); nothing is fetched.
#pragma once

#include <string>

#include "core/artefact.h"

namespace trackride::reports {

// `roads`: what roads.json holds (pipeline/run_tables.h).
std::string RoadsHtml(const Json& roads);

}  // namespace trackride::reports
