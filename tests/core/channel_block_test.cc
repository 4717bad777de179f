// The channel block both artefacts carry (core/channel_block): each artefact's members and
// messages, and the names of a channel's format and axis and of a spectrum's domain.
#include "core/channel_block.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/spectrum_io.h"
#include "files.h"

namespace trackride {
namespace {

// A tilt chart's channel with every optional member of the block.
Channel BlockSample() {
  Channel c = testing::TwoSegmentChart(10, 1).channel;
  c.speed_mps = 4.0;
  const double nyquist = 0.5 / c.spacing_m;
  c.resampling = ResamplingResponse{.method = ResampleMethod::kLinear,
                                    .median_point_spacing_m = 0.8,
                                    .frequency_cpm = {0, nyquist / 2, nyquist},
                                    .power_gain = {1, 0.9, 0.7},
                                    .compensate = true};
  return c;
}

std::vector<std::string> KeysOf(const Json& j) {
  std::vector<std::string> keys;
  for (const auto& item : j.items()) keys.push_back(item.key());
  return keys;
}

// The field an InputError names for the block `j`, read as in the artefact `in`; "" for none.
std::string FieldRefused(const Json& j, ChannelBlockIn in) {
  try {
    ChannelBlockFromJson(j, "a.json", in);
  } catch (const InputError& e) {
    return e.where().field + ": " + e.problem();
  }
  return "";
}

TEST(ChannelBlock, WritesEachArtefactsMembersInItsOrder) {
  const Channel c = BlockSample();
  EXPECT_EQ(KeysOf(ChannelBlockToJson(c, ChannelBlockIn::kChannelArtefact)),
            (std::vector<std::string>{"name", "quantity", "instrument", "format", "source_axis",
                                      "value_column", "value_unit", "distance_unit", "spacing_m",
                                      "half_base_m", "speed_mps", "resampling"}));
  EXPECT_EQ(KeysOf(ChannelBlockToJson(c, ChannelBlockIn::kSpectrumArtefact)),
            (std::vector<std::string>{"name", "quantity", "instrument", "format", "source_axis",
                                      "spacing_m", "half_base_m", "speed_mps", "resampling"}));
  Channel logged = c;
  logged.half_base_m.reset();
  logged.speed_mps.reset();
  logged.resampling.reset();
  EXPECT_EQ(KeysOf(ChannelBlockToJson(logged, ChannelBlockIn::kSpectrumArtefact)),
            (std::vector<std::string>{"name", "quantity", "instrument", "format", "source_axis",
                                      "spacing_m"}));
}

TEST(ChannelBlock, ReadsBackWhatItWrote) {
  const Channel c = BlockSample();
  for (const ChannelBlockIn in :
       {ChannelBlockIn::kChannelArtefact, ChannelBlockIn::kSpectrumArtefact}) {
    const Channel b = ChannelBlockFromJson(ChannelBlockToJson(c, in), "a.json", in);
    EXPECT_EQ(b.name, c.name);
    EXPECT_EQ(b.quantity, c.quantity);
    EXPECT_EQ(b.instrument, c.instrument);
    EXPECT_EQ(b.format, c.format);
    EXPECT_EQ(b.source_axis, c.source_axis);
    EXPECT_EQ(b.spacing_m, c.spacing_m);
    EXPECT_EQ(b.half_base_m, c.half_base_m);
    EXPECT_EQ(b.speed_mps, c.speed_mps);
    ASSERT_TRUE(b.resampling.has_value());
    EXPECT_EQ(b.resampling->power_gain, c.resampling->power_gain);
    EXPECT_TRUE(b.segments.empty());
  }
}

TEST(ChannelBlock, NamesAnAbsentMemberAsEachArtefactAlwaysHas) {
  const Json j = ChannelBlockToJson(BlockSample(), ChannelBlockIn::kSpectrumArtefact);
  for (const char* key : {"name", "quantity", "instrument", "format", "source_axis"}) {
    Json spoilt = j;
    spoilt.erase(key);
    EXPECT_EQ(FieldRefused(spoilt, ChannelBlockIn::kChannelArtefact),
              std::string(key) + ": expected this member");
    EXPECT_EQ(FieldRefused(spoilt, ChannelBlockIn::kSpectrumArtefact),
              "channel." + std::string(key) + ": expected this member");
  }
  Json spoilt = j;
  spoilt.erase("spacing_m");
  for (const ChannelBlockIn in :
       {ChannelBlockIn::kChannelArtefact, ChannelBlockIn::kSpectrumArtefact}) {
    EXPECT_EQ(FieldRefused(spoilt, in), "channel.spacing_m: expected this member");
  }
}

TEST(ChannelBlock, RefusesANameNoTableHas) {
  const Json j = ChannelBlockToJson(BlockSample(), ChannelBlockIn::kSpectrumArtefact);
  const std::vector<std::pair<std::string, std::string>> cases{
      {"quantity", "channel.quantity: expected " + AllQuantityNames()},
      {"instrument", "channel.instrument: expected " + AllInstrumentNames()},
      {"format", "channel.format: expected chart | logged"},
      {"source_axis", "channel.source_axis: expected distance | time"},
  };
  for (const auto& [key, message] : cases) {
    Json spoilt = j;
    spoilt[key] = "Chart";
    for (const ChannelBlockIn in :
         {ChannelBlockIn::kChannelArtefact, ChannelBlockIn::kSpectrumArtefact}) {
      EXPECT_EQ(FieldRefused(spoilt, in), message);
    }
  }
  // Each pair of names is checked once both its members are read: quantity and instrument,
  // then format and source_axis.
  Json spoilt = j;
  spoilt["quantity"] = "twist";
  spoilt.erase("instrument");
  EXPECT_EQ(FieldRefused(spoilt, ChannelBlockIn::kSpectrumArtefact),
            "channel.instrument: expected this member");
  spoilt = j;
  spoilt["format"] = "chrat";
  spoilt.erase("source_axis");
  EXPECT_EQ(FieldRefused(spoilt, ChannelBlockIn::kSpectrumArtefact),
            "channel.source_axis: expected this member");
  spoilt["source_axis"] = "time";
  spoilt["instrument"] = "laser";
  EXPECT_EQ(FieldRefused(spoilt, ChannelBlockIn::kSpectrumArtefact),
            "channel.instrument: expected " + AllInstrumentNames());
}

// The artefacts' readers, which a misspelt format or axis once passed unnoticed.
TEST(ChannelBlock, BothArtefactsRefuseAMisspeltFormatOrAxis) {
  const std::filesystem::path dir = testing::FreshDir("channel_block");
  const ChannelArtefact c = testing::TwoSegmentChart(10, 2);
  SpectrumArtefact s{.survey = c.survey, .channel = c.channel};
  s.spectrum = {.name = "cl",
                .value_unit = "rad",
                .frequency = {0, 0.5},
                .density = {1e-6, 1e-6},
                .dof = {2, 2},
                .masked = {1, 0},
                .bin_width = 0.5};
  using Read = std::function<void(const std::filesystem::path&)>;
  const std::vector<std::pair<std::string, Read>> artefacts{
      {WriteChannelArtefact(dir, c) + ".json",
       [](const std::filesystem::path& p) { ReadChannelArtefact(p); }},
      {WriteSpectrumArtefact(dir, s),
       [](const std::filesystem::path& p) { ReadSpectrumArtefact(p); }},
  };
  for (const auto& [name, read] : artefacts) {
    const Json written = ReadJsonFile(dir / name);
    for (const char* key : {"format", "source_axis"}) {
      Json j = written;
      j["channel"][key] = "Chart";
      WriteFile(dir / name, j.dump(2) + "\n");
      try {
        read(dir / name);
        ADD_FAILURE() << name << " read with " << key << " \"Chart\"";
      } catch (const InputError& e) {
        EXPECT_EQ(e.where().field, std::string("channel.") + key) << name;
      }
    }
  }
}

TEST(ChannelBlock, FormatAxisAndDomainHaveTheirEnums) {
  const Channel c = BlockSample();
  EXPECT_EQ(c.format, ChannelFormat::kChart);
  EXPECT_EQ(c.source_axis, SourceAxis::kDistance);
  EXPECT_EQ(kChannelFormatNames.Parse("logged"), ChannelFormat::kLogged);
  EXPECT_EQ(kSourceAxisNames.Parse("time"), SourceAxis::kTime);
  EXPECT_FALSE(kChannelFormatNames.Parse("").has_value());
  EXPECT_EQ(kChannelFormatNames.Name(ChannelFormat::kLogged), "logged");
  EXPECT_EQ(kSourceAxisNames.Alternatives(), "distance | time");

  const Spectrum s;
  EXPECT_EQ(s.domain, SpectrumDomain::kMeasured);
  EXPECT_EQ(kSpectrumDomainNames.Parse("track"), SpectrumDomain::kTrack);
  EXPECT_FALSE(kSpectrumDomainNames.Parse("Track").has_value());
  EXPECT_EQ(kSpectrumDomainNames.Alternatives(), "measured | track");
}

}  // namespace
}  // namespace trackride
