// The "channel" block of the channel artefact and of the spectrum artefact: the description of a
// channel (name, quantity, instrument, format, axis, grid, vehicle geometry, a chart's
// resampling), written and read by one codec for both. Layouts in docs/formats.md.
#pragma once

#include <string>

#include "core/artefact.h"
#include "core/channel.h"

namespace trackride {

// The artefact a channel block is in: each keeps the members and messages of its format.
enum class ChannelBlockIn {
  // The channel artefact: after source_axis come its data file's value_column, value_unit and
  // distance_unit; its segments and gaps are members of the artefact. An absent or mistyped
  // name, quantity, instrument, format or source_axis is named without the "channel." prefix.
  kChannelArtefact,
  // The spectrum artefact, which appends the channel's "segments" to the block.
  kSpectrumArtefact,
};

// The block of `c`, members in file order: name, quantity, instrument, format, source_axis,
// (in the channel artefact) value_column, value_unit, distance_unit, then spacing_m, half_base_m
// and speed_mps where given, resampling where there is one.
Json ChannelBlockToJson(const Channel& c, ChannelBlockIn in);

// Reads the block `ch` of `file` back, without segments or gaps (the artefact's to read). The
// names are checked against their tables (format and source_axis too), the numbers against the
// bounds of core/channel.h (the grid) and core/physical_ranges.h (half base, speed), a
// resampling response as ResamplingFromJson does. Throws InputError
// naming the field ("channel.spacing_m") otherwise.
Channel ChannelBlockFromJson(const Json& ch, const std::string& file, ChannelBlockIn in);

// A chart's resampling response, as the "resampling" member of a channel (both artefacts).
Json ToJson(const ResamplingResponse& r);
// Checks the table: uniform from 0 to the grid's Nyquist frequency 0.5 / spacing_m.
ResamplingResponse ResamplingFromJson(const Json& j, const std::string& file,
                                      const std::string& prefix, double spacing_m);
// Reads spacing_m, half_base_m and speed_mps of the channel object `ch` (fields `prefix` + key)
// into `c`, the spacing within the bounds of core/channel.h, the half base and the speed within
// their entries of core/physical_ranges.h. Throws InputError otherwise.
void ReadChannelGeometry(const Json& ch, const std::string& file, const std::string& prefix,
                         Channel& c);

}  // namespace trackride
