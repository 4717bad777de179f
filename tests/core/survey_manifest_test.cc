// survey.toml's schema (core/survey_manifest.h): what ManifestText writes, ReadSurvey and
// ReadChannel read back; and the checks of a survey or channel built in code refuse what the
// reader refuses, with its message.
#include "core/survey_manifest.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "core/error.h"
#include "tests/core/files.h"

namespace trackride {
namespace {

namespace fs = std::filesystem;

SurveyInfo StatedSurvey() {
  return {.colliery = "Ellington",
          .road = "Main arterial road",
          .date = "1983-10-04",
          .gauge_m = 0.762,
          .bed = "concrete",
          .vehicles = {"two_axle_car", "gondola_car"}};
}

ChannelSpec StatedTiltChart() {
  return {.name = "cross-level",
          .file_relative = "cl.csv",
          .quantity = Quantity::kCrossLevel,
          .instrument = Instrument::kTilt,
          .format = ChannelFormat::kChart,
          .x = {"distance", *FindUnit("m")},
          .y = {"roll", *FindUnit("deg")},
          .half_base_m = 1.25,
          .spacing_m = 0.36};
}

// An axle accelerometer against time, in a subfolder, its fields separated by ';'.
ChannelSpec StatedAxleByTime() {
  ChannelSpec c = StatedTiltChart();
  c.name = "axle";
  c.file_relative = "data/axle.csv";
  c.quantity = Quantity::kVerticalProfile;
  c.instrument = Instrument::kAxleAccelerometer;
  c.format = ChannelFormat::kLogged;
  c.x = {"time", *FindUnit("s")};
  c.y = {"accel", *FindUnit("g")};
  c.half_base_m.reset();
  c.spacing_m.reset();
  c.speed_mph = 21;
  c.delimiter = ';';
  return c;
}

struct ReadBack {
  SurveyInfo survey;
  std::vector<ChannelSpec> channels;
};

// `text` as the survey.toml of folder `dir`, read as ingest reads it.
ReadBack ReadManifestText(const fs::path& dir, const std::string& text) {
  std::ofstream(dir / "survey.toml") << text;
  const std::string file = (dir / "survey.toml").string();
  const toml::table root = ParseTomlFile(dir / "survey.toml", file);
  ReadBack r;
  r.survey = ReadSurvey(*root["survey"].as_table(), file, DateForm::kTomlDate);
  for (const toml::node& node : *root["channel"].as_array()) {
    r.channels.push_back(ReadChannel(*node.as_table(), file, dir, r.channels));
  }
  return r;
}

TEST(SurveyManifest, WhatIsWrittenIsReadBack) {
  const fs::path dir = testing::FreshDir("manifest_round_trip");
  const std::vector<ChannelSpec> stated{StatedTiltChart(), StatedAxleByTime()};
  EXPECT_FALSE(SurveyProblem(StatedSurvey()));
  for (const ChannelSpec& c : stated) EXPECT_FALSE(ChannelProblem(c)) << ChannelProblem(c)->problem;
  const ReadBack r = ReadManifestText(dir, ManifestText(StatedSurvey(), stated));
  EXPECT_EQ(r.survey.colliery, "Ellington");
  EXPECT_EQ(r.survey.road, "Main arterial road");
  EXPECT_EQ(r.survey.date, "1983-10-04");
  EXPECT_EQ(r.survey.gauge_m, 0.762);
  EXPECT_EQ(r.survey.bed, "concrete");
  EXPECT_EQ(r.survey.vehicles, StatedSurvey().vehicles);
  ASSERT_EQ(r.channels.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const ChannelSpec &a = stated[i], &b = r.channels[i];
    EXPECT_EQ(b.name, a.name);
    EXPECT_EQ(b.file_relative, a.file_relative);
    EXPECT_EQ(b.file, fs::weakly_canonical(dir / a.file_relative));
    EXPECT_EQ(b.quantity, a.quantity);
    EXPECT_EQ(b.instrument, a.instrument);
    EXPECT_EQ(b.format, a.format);
    EXPECT_EQ(b.x.column, a.x.column);
    EXPECT_EQ(b.x.unit.name, a.x.unit.name);
    EXPECT_EQ(b.y.column, a.y.column);
    EXPECT_EQ(b.y.unit.name, a.y.unit.name);
    EXPECT_EQ(b.half_base_m, a.half_base_m);
    EXPECT_EQ(b.spacing_m, a.spacing_m);
    EXPECT_EQ(b.speed_mph, a.speed_mph);
    EXPECT_EQ(b.delimiter, a.delimiter);
  }
}

// The message ReadChannel gives for `text`, and its field.
InputError ManifestReadError(const fs::path& dir, const std::string& text) {
  try {
    ReadManifestText(dir, text);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "read without an error:\n" << text;
  return InputError({}, "");
}

// A value spoilt by `spoil`, and the key that states it.
template <typename T>
struct Spoilt {
  std::string key;
  std::function<void(T&)> spoil;
};

// The check's `problem` with a value is at `key`, and the reader of `text`, which states the
// value, refuses it at the key of `table` with the same words.
void ExpectTheReaderRefusesAlike(const fs::path& dir, const std::optional<ManifestProblem>& problem,
                                 const std::string& key, const std::string& table,
                                 const std::string& text) {
  ASSERT_TRUE(problem) << key;
  EXPECT_EQ(problem->key, key);
  const InputError e = ManifestReadError(dir, text);
  EXPECT_EQ(e.where().field, table + "." + key);
  EXPECT_EQ(e.problem(), problem->problem);
}

TEST(SurveyManifest, TheChecksOfAChannelBuiltInCodeAreTheReadersOwn) {
  const fs::path dir = testing::FreshDir("manifest_channel_checks");
  const std::vector<Spoilt<ChannelSpec>> cases = {
      {"name", [](ChannelSpec& c) { c.name = "cross\nlevel"; }},
      {"instrument", [](ChannelSpec& c) { c.instrument = Instrument::kGradient; }},
      {"file", [](ChannelSpec& c) { c.file_relative = "/etc/passwd"; }},
      {"y.units", [](ChannelSpec& c) { c.y.unit = *FindUnit("mm"); }},
      {"half_base_m", [](ChannelSpec& c) { c.half_base_m = 0; }},
      {"half_base_m", [](ChannelSpec& c) { c.half_base_m.reset(); }},
      {"spacing_m", [](ChannelSpec& c) { c.spacing_m = 1000; }},
      {"spacing_m", [](ChannelSpec& c) { c.format = ChannelFormat::kLogged; }},
      {"speed_mph", [](ChannelSpec& c) { c.speed_mph = 1e17; }},
      {"speed_mph", [](ChannelSpec& c) { c.x.unit = *FindUnit("s"); }},
  };
  for (const auto& k : cases) {
    ChannelSpec c = StatedTiltChart();
    k.spoil(c);
    ExpectTheReaderRefusesAlike(dir, ChannelProblem(c), k.key, "channel",
                                ManifestText(StatedSurvey(), {c}));
  }
  // ingest asks this of the data file's header, where it reads the record (ingest/ingest.cc).
  ChannelSpec same = StatedTiltChart();
  same.y.column = "distance";
  ASSERT_TRUE(ChannelProblem(same));
  EXPECT_EQ(ChannelProblem(same)->key, "y.column");
}

TEST(SurveyManifest, TheChecksOfASurveyBuiltInCodeAreTheReadersOwn) {
  const fs::path dir = testing::FreshDir("manifest_survey_checks");
  const std::vector<Spoilt<SurveyInfo>> cases = {
      {"colliery", [](SurveyInfo& s) { s.colliery = "Elling\x1bton"; }},
      {"gauge_m", [](SurveyInfo& s) { s.gauge_m = 762; }},
      {"bed", [](SurveyInfo& s) { s.bed = "balast"; }},
      {"vehicles", [](SurveyInfo& s) { s.vehicles.push_back("two_axle_car"); }},
  };
  for (const auto& k : cases) {
    SurveyInfo s = StatedSurvey();
    k.spoil(s);
    ExpectTheReaderRefusesAlike(dir, SurveyProblem(s), k.key, "survey",
                                ManifestText(s, {StatedTiltChart()}));
  }
  // A date TOML would not read is never written.
  for (const char* date : {"1983-02-29", "1983-13-01", "83-10-04", "1983-10-4x"}) {
    SurveyInfo s = StatedSurvey();
    s.date = date;
    ASSERT_TRUE(SurveyProblem(s)) << date;
    EXPECT_EQ(SurveyProblem(s)->key, "date");
  }
  SurveyInfo leap = StatedSurvey();
  leap.date = "1984-02-29";
  EXPECT_FALSE(SurveyProblem(leap));
}

}  // namespace
}  // namespace trackride
