// The spectrum artefact (core/spectrum_io): exact round trip, gaps at masked bins, errors.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "core/error.h"
#include "core/spectrum_io.h"

namespace trackride {
namespace {

std::filesystem::path FreshDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("trackride_spectral_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

SpectrumArtefact Sample() {
  SpectrumArtefact a;
  a.survey = {"Ellington", "arterial", "1983-10-04", 0.762, "concrete"};
  a.channel.name = "cross level/1";
  a.channel.quantity = Quantity::kCrossLevel;
  a.channel.instrument = Instrument::kTilt;
  a.channel.format = ChannelFormat::kChart;
  a.channel.source_axis = SourceAxis::kDistance;
  a.channel.spacing_m = 0.36;
  a.channel.half_base_m = 1.25;
  a.channel.segments.push_back({0.0, std::vector<double>(256, 0.0)});
  Spectrum& s = a.spectrum;
  s.name = a.channel.name;
  s.quantity = Quantity::kCrossLevel;
  s.instrument = Instrument::kTilt;
  s.value_unit = "rad";
  s.bin_width = 1 / 92.16;
  for (int k = 0; k < 129; ++k) {
    s.frequency.push_back(k * s.bin_width);
    s.density.push_back(k == 0 ? 1e-300 : 3e-8 / std::pow(k * s.bin_width, 2) / 3.0);
    s.dof.push_back(k == 0 || k == 128 ? 1.0 : 2.0);
    s.lower.push_back(s.density.back() * 0.271);
    s.upper.push_back(s.density.back() * 39.5);
    s.masked.push_back(k == 0 || k == 90 ? 1 : 0);
  }
  a.estimation = {{"window", "hann"}};
  a.provenance = {{"command", "psd"}};
  a.extra_columns.push_back({"response_sq", "rad^2/m^2", std::vector<double>(129, 0.1 / 3)});
  return a;
}

// Either data file, HDF5 (the default) or CSV.
class EitherFormat : public ::testing::TestWithParam<DataFormat> {
 protected:
  std::string Ext() const { return GetParam() == DataFormat::kHdf5 ? ".psd.h5" : ".psd.csv"; }
  // A folder of its own: ctest runs the two formats' tests at once.
  std::filesystem::path Dir(const std::string& name) const {
    return FreshDir(name + "_" + std::string(DataFormatName(GetParam())));
  }
};
INSTANTIATE_TEST_SUITE_P(SpectrumArtefact, EitherFormat,
                         ::testing::Values(DataFormat::kHdf5, DataFormat::kCsv),
                         [](const auto& p) { return std::string(DataFormatName(p.param)); });

TEST_P(EitherFormat, RoundTripsBitIdentically) {
  const auto dir = Dir("roundtrip");
  const SpectrumArtefact a = Sample();
  const std::string name = WriteSpectrumArtefact(dir, a, GetParam());
  EXPECT_EQ(name, "cross_level_1.psd.json");
  const SpectrumArtefact b = ReadSpectrumArtefact(dir / name);
  EXPECT_EQ(b.spectrum.frequency, a.spectrum.frequency);
  EXPECT_EQ(b.spectrum.density, a.spectrum.density);
  EXPECT_EQ(b.spectrum.dof, a.spectrum.dof);
  EXPECT_EQ(b.spectrum.lower, a.spectrum.lower);
  EXPECT_EQ(b.spectrum.upper, a.spectrum.upper);
  EXPECT_EQ(b.spectrum.masked, a.spectrum.masked);
  EXPECT_EQ(b.spectrum.bin_width, a.spectrum.bin_width);
  EXPECT_EQ(b.spectrum.name, a.spectrum.name);
  EXPECT_EQ(b.spectrum.value_unit, "rad");
  EXPECT_EQ(b.spectrum.domain, SpectrumDomain::kMeasured);
  EXPECT_EQ(b.channel.half_base_m, 1.25);
  EXPECT_EQ(b.survey.gauge_m, 0.762);
  ASSERT_EQ(b.extra_columns.size(), 1u);
  EXPECT_EQ(b.extra_columns[0].values, a.extra_columns[0].values);
  EXPECT_EQ(b.extra_columns[0].unit, "rad^2/m^2");
  EXPECT_EQ(b.estimation["window"], "hann");
  // Same artefact, same bytes.
  const auto dir2 = Dir("roundtrip2");
  WriteSpectrumArtefact(dir2, b, GetParam());
  auto slurp = [](const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  EXPECT_EQ(slurp(dir / ("cross_level_1" + Ext())), slurp(dir2 / ("cross_level_1" + Ext())));
  EXPECT_EQ(slurp(dir / name), slurp(dir2 / name));
}

TEST_P(EitherFormat, AMaskedBinMayCarryNoValueButAnUnmaskedOneMust) {
  const auto dir = Dir("gaps");
  SpectrumArtefact a = Sample();
  a.spectrum.domain = SpectrumDomain::kTrack;
  a.spectrum.density[90] = std::numeric_limits<double>::quiet_NaN();
  a.spectrum.lower[90] = a.spectrum.upper[90] = a.spectrum.density[90];
  const std::string name = WriteSpectrumArtefact(dir, a, GetParam());
  const SpectrumArtefact b = ReadSpectrumArtefact(dir / name);
  EXPECT_TRUE(std::isnan(b.spectrum.density[90]));
  EXPECT_EQ(b.spectrum.masked[90], 1);
  EXPECT_EQ(b.spectrum.density[89], a.spectrum.density[89]);
  a.spectrum.density[91] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(WriteSpectrumArtefact(dir, a, GetParam()), std::logic_error);
}

TEST(SpectrumArtefact, MalformedFilesAreInputErrorsNamingTheField) {
  const auto dir = FreshDir("bad");
  const std::string name = WriteSpectrumArtefact(dir, Sample(), DataFormat::kCsv);
  // Blank an unmasked density in the CSV.
  std::ifstream in(dir / "cross_level_1.psd.csv");
  std::string csv((std::istreambuf_iterator<char>(in)), {});
  in.close();
  const auto line3 = csv.find('\n', csv.find('\n', csv.find('\n') + 1) + 1);  // end of bin 1's row
  const auto row2 = csv.find('\n') + 1;
  const auto row3 = csv.find('\n', row2) + 1;
  const auto comma1 = csv.find(',', row3);
  const auto comma2 = csv.find(',', comma1 + 1);
  ASSERT_LT(comma2, line3);
  std::string bad = csv.substr(0, comma1 + 1) + csv.substr(comma2);
  { std::ofstream(dir / "cross_level_1.psd.csv") << bad; }
  try {
    ReadSpectrumArtefact(dir / name);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().field, "density");
    EXPECT_EQ(e.where().line, 3);
  }
  { std::ofstream(dir / "not.json") << "{\"artefact\": \"trackride.channel\"}"; }
  EXPECT_THROW(ReadSpectrumArtefact(dir / "not.json"), InputError);
  EXPECT_THROW(ReadSpectrumArtefact(dir / "missing.json"), InputError);
}

}  // namespace
}  // namespace trackride
