// synth states its survey.toml through the schema ingest reads (core/survey_manifest.h): what it
// writes reads back as ManifestChannel says, and what ingest would refuse it does not write.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/survey_manifest.h"
#include "synth/synth.h"
#include "tests/folders/folders.h"

namespace trackride::synth {
namespace {

namespace fs = std::filesystem;

// A logged record of the vertical profile, 120 m long.
ChannelSpec LoggedProfile(const std::string& name, Instrument instrument, PowerLaw law, double step,
                          const std::string& x_units, const std::string& y_units) {
  return {.name = name,
          .quantity = Quantity::kVerticalProfile,
          .instrument = instrument,
          .law = law,
          .format = ChannelFormat::kLogged,
          .length_m = 120,
          .sample_step = step,
          .x_units = x_units,
          .y_units = y_units};
}

// A tilt chart, an axle accelerometer logged by time and a direct record in feet.
SurveySpec ThreeKindsSpec() {
  SurveySpec s;
  s.survey = {.colliery = "Blidworth",
              .road = "Abdy seam",
              .date = "1982-08-03",
              .gauge_m = 0.762,
              .vehicles = {"two_axle_car"}};
  ChannelSpec accelerometer = LoggedProfile("accelerometer", Instrument::kAxleAccelerometer,
                                            {.a = 4e-8, .n = 4}, 0.01, "s", "g");
  accelerometer.by_time = true;
  accelerometer.speed_mph = 15;
  ChannelSpec profile =
      LoggedProfile("profile", Instrument::kDirect, {.a = 1e-7, .n = 3}, 0.5, "ft", "mm");
  profile.omega_min_cpm = 0.02;
  profile.file = "vp.csv";
  profile.y_column = "z";
  s.channels = {{.name = "roll", .law = {.a = 3e-8, .n = 2}, .half_base_m = 1.25, .y_units = "deg"},
                accelerometer,
                profile};
  return s;
}

TEST(SynthManifest, WhatSynthWritesReadsBackAsItsManifestChannels) {
  const fs::path dir = folders::FreshDir("round-trip");
  const SurveySpec spec = ThreeKindsSpec();
  WriteSurvey(spec, dir);
  const std::string file = (dir / "survey.toml").string();
  const toml::table root = ParseTomlFile(dir / "survey.toml", file);
  const SurveyInfo survey = ReadSurvey(*root["survey"].as_table(), file, DateForm::kTomlDate);
  EXPECT_EQ(survey.date, "1982-08-03");
  EXPECT_EQ(survey.vehicles, spec.survey.vehicles);
  std::vector<trackride::ChannelSpec> read;
  for (const toml::node& node : *root["channel"].as_array()) {
    read.push_back(ReadChannel(*node.as_table(), file, dir, read));
  }
  ASSERT_EQ(read.size(), spec.channels.size());
  for (std::size_t i = 0; i < read.size(); ++i) {
    const trackride::ChannelSpec stated = ManifestChannel(spec.channels[i]);
    EXPECT_EQ(read[i].name, stated.name);
    EXPECT_EQ(read[i].file_relative, stated.file_relative);
    EXPECT_EQ(read[i].instrument, stated.instrument);
    EXPECT_EQ(read[i].format, stated.format);
    EXPECT_EQ(read[i].x.column, stated.x.column);
    EXPECT_EQ(read[i].x.unit.name, stated.x.unit.name);
    EXPECT_EQ(read[i].y.column, stated.y.column);
    EXPECT_EQ(read[i].y.unit.name, stated.y.unit.name);
    EXPECT_EQ(read[i].half_base_m, stated.half_base_m);
    EXPECT_EQ(read[i].spacing_m, stated.spacing_m);
    EXPECT_EQ(read[i].speed_mph, stated.speed_mph);
  }
  EXPECT_EQ(read[0].half_base_m, 1.25);
  EXPECT_EQ(read[0].spacing_m, 0.36);
  EXPECT_EQ(read[1].speed_mph, 15);
  EXPECT_EQ(read[2].x.unit.name, "ft");
}

// The field of the InputError `f` throws ("" for none).
std::string ThrownField(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.where().field;
  }
  return "";
}

std::string ManifestRefusal(const SurveySpec& s) {
  return ThrownField([&] { s.Validate(); });
}

TEST(SynthManifest, RefusesToStateWhatIngestWouldRefuse) {
  EXPECT_EQ(ManifestRefusal(ThreeKindsSpec()), "");
  SurveySpec wide = ThreeKindsSpec();  // a grid spacing beyond survey.toml's range
  wide.channels[0].grid_spacing_m = 150;
  wide.channels[0].omega_min_cpm = 0.001;
  EXPECT_EQ(ManifestRefusal(wide), "channel[1].grid_spacing_m");
  SurveySpec same = ThreeKindsSpec();  // x and y in one column
  same.channels[2].x_column = "z";
  EXPECT_EQ(ManifestRefusal(same), "channel[3].y_column");
  SurveySpec stems = ThreeKindsSpec();  // two names for the same output files of ingest
  stems.channels[1].name = "pro file";
  stems.channels[2].name = "pro_file";
  EXPECT_EQ(ManifestRefusal(stems), "channel[3].name");
  SurveySpec index = ThreeKindsSpec();
  index.channels[2].name = "index";
  EXPECT_EQ(ManifestRefusal(index), "channel[3].name");
  SurveySpec date = ThreeKindsSpec();
  date.survey.date = "1982-02-29";
  EXPECT_EQ(ManifestRefusal(date), "survey.date");
  SurveySpec vehicles = ThreeKindsSpec();
  vehicles.survey.vehicles.push_back("");
  EXPECT_EQ(ManifestRefusal(vehicles), "survey.vehicles");
}

TEST(SynthManifest, TheSpecsSurveyTableIsSurveyTomls) {
  const fs::path dir = folders::FreshDir("spec-survey");
  const std::string channel =
      "\n[[channel]]\nname = \"roll\"\nquantity = \"cross_level\"\ninstrument = \"tilt\"\na = "
      "3e-8\nn = 2\n"
      "half_base_m = 1.25\n";
  const auto read = [&](const std::string& survey) {
    std::ofstream(dir / "synth.toml")
        << "[survey]\ncolliery = \"C\"\nroad = \"R\"\ngauge_m = 0.762\n" + survey + channel;
    return ReadSurveySpec(dir / "synth.toml");
  };
  EXPECT_EQ(read("date = \"1984-02-29\"\nvehicles = [\"two_axle_car\"]\n").survey.vehicles,
            std::vector<std::string>{"two_axle_car"});
  EXPECT_EQ(ThrownField([&] { read("date = \"1983-02-29\"\n"); }), "survey.date");
  EXPECT_EQ(ThrownField([&] { read("date = 1983-10-04\nbed = \"balast\"\n"); }), "survey.bed");
  EXPECT_EQ(ThrownField([&] { read("date = 1983-10-04\nvehicles = []\n"); }), "survey.vehicles");
}

}  // namespace
}  // namespace trackride::synth
