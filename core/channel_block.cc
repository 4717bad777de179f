#include "core/channel_block.h"

#include <cmath>

#include "core/error.h"
#include "core/physical_ranges.h"

namespace trackride {
namespace {

// The value of the name `name` the block's member `key` holds; InputError (field
// "channel.<key>", the alternatives) for a name the table lacks.
template <typename E, std::size_t N>
E ChannelBlockName(const std::string& name, const char* key, const std::string& file,
                   const EnumNames<E, N>& names) {
  const std::optional<E> value = names.Parse(name);
  if (!value) {
    throw InputError({.file = file, .field = std::string("channel.") + key},
                     "expected " + names.Alternatives());
  }
  return *value;
}

}  // namespace

Json ChannelBlockToJson(const Channel& c, ChannelBlockIn in) {
  Json j{{"name", c.name},
         {"quantity", std::string(QuantityName(c.quantity))},
         {"instrument", std::string(InstrumentName(c.instrument))},
         {"format", std::string(kChannelFormatNames.Name(c.format))},
         {"source_axis", std::string(kSourceAxisNames.Name(c.source_axis))}};
  if (in == ChannelBlockIn::kChannelArtefact) {  // what a reader of the data file alone needs
    j["value_column"] = c.value_column();
    j["value_unit"] = std::string(SiUnitName(c.value_dimension()));
    j["distance_unit"] = "m";
  }
  j["spacing_m"] = c.spacing_m;
  if (c.half_base_m) j["half_base_m"] = *c.half_base_m;
  if (c.speed_mps) j["speed_mps"] = *c.speed_mps;
  if (c.resampling) j["resampling"] = ToJson(*c.resampling);
  return j;
}

Channel ChannelBlockFromJson(const Json& ch, const std::string& file, ChannelBlockIn in) {
  // The channel artefact has always named these members' absence without the block's prefix.
  const std::string member_prefix = in == ChannelBlockIn::kChannelArtefact ? "" : "channel.";
  Channel c;
  c.name = JsonMember<std::string>(ch, "name", file, member_prefix);
  const auto quantity = JsonMember<std::string>(ch, "quantity", file, member_prefix);
  const auto instrument = JsonMember<std::string>(ch, "instrument", file, member_prefix);
  c.quantity = ChannelBlockName(quantity, "quantity", file, kQuantityNames);
  c.instrument = ChannelBlockName(instrument, "instrument", file, kInstrumentNames);
  const auto format = JsonMember<std::string>(ch, "format", file, member_prefix);
  const auto source_axis = JsonMember<std::string>(ch, "source_axis", file, member_prefix);
  c.format = ChannelBlockName(format, "format", file, kChannelFormatNames);
  c.source_axis = ChannelBlockName(source_axis, "source_axis", file, kSourceAxisNames);
  ReadChannelGeometry(ch, file, "channel.", c);
  if (ch.contains("resampling")) {
    c.resampling =
        ResamplingFromJson(ch.at("resampling"), file, "channel.resampling.", c.spacing_m);
  }
  return c;
}

Json ToJson(const ResamplingResponse& r) {
  Json j{
      {"method", std::string(kResampleMethodNames.Name(r.method))},
      {"median_point_spacing_m", r.median_point_spacing_m},
      {"compensate", r.compensate},
      {"power_gain_rule",
       "mean over grid samples of (1-t)^2 + t^2 + 2t(1-t)cos(2 pi f L): t the sample's position in "
       "the gap L between the digitised points around it (linear interpolation, random phase)"},
      {"frequency_cpm", r.frequency_cpm},
      {"power_gain", r.power_gain}};
  if (!r.note.empty()) j["note"] = r.note;
  return j;
}

ResamplingResponse ResamplingFromJson(const Json& j, const std::string& file,
                                      const std::string& prefix, double spacing_m) {
  ResamplingResponse r;
  const auto method = JsonMember<std::string>(j, "method", file, prefix);
  r.median_point_spacing_m = JsonNumber(j, "median_point_spacing_m", file, prefix, 0,
                                        kMaxDistance_m, "a point spacing in m");
  r.compensate = JsonMember<bool>(j, "compensate", file, prefix);
  r.frequency_cpm = JsonMember<std::vector<double>>(j, "frequency_cpm", file, prefix);
  r.power_gain = JsonMember<std::vector<double>>(j, "power_gain", file, prefix);
  if (j.contains("note")) r.note = JsonMember<std::string>(j, "note", file, prefix);
  const std::optional<ResampleMethod> parsed = kResampleMethodNames.Parse(method);
  if (!parsed) {
    throw InputError({.file = file, .field = prefix + "method"},
                     "expected " + kResampleMethodNames.Alternatives());
  }
  r.method = *parsed;
  if (!(r.median_point_spacing_m > 0)) {
    throw InputError({.file = file, .field = prefix + "median_point_spacing_m"},
                     "expected a spacing > 0 m");
  }
  if (r.power_gain.size() != r.frequency_cpm.size() || (r.compensate && r.power_gain.size() < 2)) {
    throw InputError({.file = file, .field = prefix + "power_gain"},
                     "expected one gain per frequency_cpm value (at least 2 to compensate)");
  }
  // PowerGainAt interpolates in a uniform table from 0 to the grid's Nyquist frequency.
  const std::size_t n = r.frequency_cpm.size();
  if (n >= 2) {
    const double nyquist = 0.5 / spacing_m, step = nyquist / static_cast<double>(n - 1);
    for (std::size_t i = 0; i < n; ++i) {
      if (!(std::abs(r.frequency_cpm[i] - step * static_cast<double>(i)) <= 1e-9 * nyquist)) {
        throw InputError({.file = file, .field = prefix + "frequency_cpm"},
                         "expected a uniform table from 0 to the grid's Nyquist frequency " +
                             FormatDouble(nyquist) + " cycles/m");
      }
    }
  }
  for (double g : r.power_gain) {
    if (!(g > 0 && g <= 1 + 1e-12)) {
      throw InputError({.file = file, .field = prefix + "power_gain"}, "expected gains in (0, 1]");
    }
  }
  return r;
}

void ReadChannelGeometry(const Json& ch, const std::string& file, const std::string& prefix,
                         Channel& c) {
  c.spacing_m = JsonNumber(ch, "spacing_m", file, prefix, kMinSpacing_m, kMaxSpacing_m,
                           "a grid spacing in m");
  if (ch.contains("half_base_m")) {
    c.half_base_m = JsonNumber(ch, "half_base_m", file, prefix, kHalfBase_m.min, kHalfBase_m.max,
                               "a half base in m");
  }
  if (ch.contains("speed_mps")) {
    c.speed_mps = JsonNumber(ch, "speed_mps", file, prefix, kChannelSpeed_mps.min,
                             kChannelSpeed_mps.max, "a speed in m/s");
  }
}

}  // namespace trackride
