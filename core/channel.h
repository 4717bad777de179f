// A survey channel on a uniform distance grid: what ingest produces and spectral reads.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/artefact.h"
#include "core/enum_names.h"
#include "core/track.h"

namespace trackride {

// Bounds no survey reaches, checked wherever a channel is read (survey files and artefacts), so
// that every later product, square and step count stays finite: a distance within 1000 km of
// the start, a reading within 1e6 of its SI unit (m, rad, m/s2), a grid step from 10 um to 100 m.
inline constexpr double kMaxDistance_m = 1e6;
inline constexpr double kMaxReadingSi = 1e6;
inline constexpr double kMinSpacing_m = 1e-5;
inline constexpr double kMaxSpacing_m = 100.0;

// A named stretch of the road ([[section]] of survey.toml): [from_m, to_m) of chainage.
struct NamedSection {
  std::string name;
  double from_m = 0, to_m = 0;
  std::int64_t manifest_line = 0;  // of the [[section]] header, for messages
};

// The road a survey run belongs to ([survey] of survey.toml).
struct SurveyInfo {
  std::string colliery;  // with `road`, identifies a road
  std::string road;
  std::string date;      // ISO 8601 date of the run, "1983-10-04"
  double gauge_m = 0;    // 2a, track gauge
  std::string bed;       // "concrete" | "ballast" | "floor", or empty if not stated
  // Vehicle classes that run on the road (`vehicles = [...]`): class names or class files,
  // as written; empty if not stated (speeds then takes --class, else every manriding class).
  std::vector<std::string> vehicles;
  // Sections named in the manifest, in chainage order (not written with the survey's JSON).
  std::vector<NamedSection> sections;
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

// How ingest puts a chart's digitised points on the grid: the resample option's value, and the
// method a chart's resampling response names.
enum class ResampleMethod {
  kLinear,  // piecewise linear between digitised points (default)
  kPchip,   // monotone piecewise cubic Hermite (Fritsch-Carlson; Boost.Math pchip)
};
inline constexpr auto kResampleMethodNames = MakeEnumNames<ResampleMethod>(
    {{ResampleMethod::kLinear, "linear"}, {ResampleMethod::kPchip, "pchip"}});

// What putting a chart's digitised points on the grid did to the spectrum (docs/spectral.md,
// "Chart resampling"). A grid sample interpolated linearly at position t in a gap of length L
// between two points passes a component of spatial frequency f with mean-square gain
// (1-t)^2 + t^2 + 2t(1-t) cos(2 pi f L) (random phase); power_gain is its mean over the grid
// samples, tabulated from 0 to the grid's Nyquist frequency 1/(2 spacing). It is the power the
// component keeps, part of it scattered to other frequencies as interpolation error (the
// coherent part is |mean H|^2); dividing by it is right while the points are dense against the
// grid (docs/spectral.md, "Chart resampling").
struct ResamplingResponse {
  ResampleMethod method = ResampleMethod::kLinear;
  double median_point_spacing_m = 0;   // of the digitised points
  std::vector<double> frequency_cpm;   // uniform, 0 .. 1/(2 spacing_m); empty for pchip
  std::vector<double> power_gain;      // at frequency_cpm, in (0, 1]
  bool compensate = false;             // true: invert divides the spectrum by power_gain
  std::string note;                    // a caveat: why not compensated (pchip), or by how much
                                       // it overshoots (points sparse against the grid)

  // power_gain at f [cycles/m], linear in the table (1 without one); throws std::out_of_range
  // for f outside the table by more than rounding.
  double PowerGainAt(double f_cpm) const;
};

// How a record was taken: digitised points of a paper chart, or samples logged on a uniform
// axis.
enum class ChannelFormat { kChart, kLogged };
inline constexpr auto kChannelFormatNames = MakeEnumNames<ChannelFormat>(
    {{ChannelFormat::kChart, "chart"}, {ChannelFormat::kLogged, "logged"}});

// What the record's x column was: a distance, or a time converted to distance by the speed.
enum class SourceAxis { kDistance, kTime };
inline constexpr auto kSourceAxisNames =
    MakeEnumNames<SourceAxis>({{SourceAxis::kDistance, "distance"}, {SourceAxis::kTime, "time"}});

struct Channel {
  std::string name;  // unique within a survey
  Quantity quantity = Quantity::kCrossLevel;
  Instrument instrument = Instrument::kDirect;
  ChannelFormat format = ChannelFormat::kChart;
  SourceAxis source_axis = SourceAxis::kDistance;
  double spacing_m = 0;              // grid step
  std::optional<double> half_base_m;  // b of the measuring vehicle, where the geometry needs it
  std::optional<double> speed_mps;    // speed of a record logged by time
  std::vector<Segment> segments;      // at least one
  std::vector<Gap> gaps;
  std::optional<ResamplingResponse> resampling;  // charts only

  Dimension value_dimension() const { return MeasuredDimension(instrument); }
  std::string value_column() const { return MeasuredColumnName(instrument, quantity); }
  std::size_t total_samples() const;
};

}  // namespace trackride
