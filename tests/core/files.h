// Files for the core tests: a fresh folder unique to the process, and a file's bytes.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "core/channel_io.h"

namespace trackride::testing {

inline std::filesystem::path FreshDir(const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("trackride_core_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::string Slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A tilt chart's channel of two segments, 100 samples and `second_samples`, seeded values.
inline ChannelArtefact TwoSegmentChart(std::size_t second_samples, unsigned seed) {
  ChannelArtefact a;
  a.survey = {"Ellington", "Main arterial road", "1983-10-04", 0.762, "concrete"};
  Channel& c = a.channel;
  c.name = "cross level";
  c.quantity = Quantity::kCrossLevel;
  c.instrument = Instrument::kTilt;
  c.format = ChannelFormat::kChart;
  c.source_axis = SourceAxis::kDistance;
  c.spacing_m = 0.36;
  c.half_base_m = 1.25;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-0.01, 0.01);
  c.segments = {{0.1, {}}, {50.3, {}}};
  for (int i = 0; i < 100; ++i) c.segments[0].values.push_back(u(rng));
  for (std::size_t i = 0; i < second_samples; ++i) c.segments[1].values.push_back(u(rng));
  c.gaps = {{36.1, 50.0, 38, false}};
  a.provenance = ToJson(Provenance{"test", Json::object(), {}});
  return a;
}

}  // namespace trackride::testing
