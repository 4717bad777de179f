// A survey channel on a uniform distance grid: what ingest produces and spectral reads.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/artefact.h"
#include "core/track.h"

namespace trackride {

// The road a survey run belongs to ([survey] of survey.toml).
struct SurveyInfo {
  std::string colliery;  // with `road`, identifies a road
  std::string road;
  std::string date;      // ISO 8601 date of the run, "1983-10-04"
  double gauge_m = 0;    // 2a, track gauge
  std::string bed;       // "concrete" | "ballast" | "floor", or empty if not stated
};

// A stretch of record without a long gap: values[i] lies at start_m + i * spacing_m.
struct Segment {
  double start_m = 0;
  std::vector<double> values;  // SI unit of the channel's MeasuredDimension
};

// A run of missing samples found by ingest. Gaps up to the stated length are filled by
// linear interpolation (interpolated = true); longer ones split the record.
struct Gap {
  double start_m = 0;        // distance of the first missing sample
  double end_m = 0;          // distance of the last missing sample
  std::int64_t samples = 0;  // number of missing samples
  bool interpolated = false;
};

struct Channel {
  std::string name;  // unique within a survey
  Quantity quantity = Quantity::kCrossLevel;
  Instrument instrument = Instrument::kDirect;
  std::string format;                // "chart" | "logged"
  std::string source_axis;           // "distance" | "time" (converted to distance by speed)
  double spacing_m = 0;              // grid step
  std::optional<double> half_base_m;  // b of the measuring vehicle, where the geometry needs it
  std::optional<double> speed_mps;    // speed of a record logged by time
  std::vector<Segment> segments;      // at least one
  std::vector<Gap> gaps;

  Dimension value_dimension() const { return MeasuredDimension(instrument); }
  std::string value_column() const { return MeasuredColumnName(instrument, quantity); }
  std::size_t total_samples() const;
};

}  // namespace trackride
