// The chain synth -> ingest -> psd -> invert -> fit in process, with every stage's defaults, as
// `trackride` runs it (app/cmd_*.cc), for the fit's tests on whole survey runs.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/channel.h"
#include "core/roughness.h"
#include "core/spectrum_io.h"
#include "fit/stage.h"
#include "ingest/ingest.h"
#include "inversion/invert.h"
#include "inversion/response.h"
#include "spectral/psd.h"
#include "synth/synth.h"

namespace trackride::testing {

// The fit's input from an inverted channel, as fit::InputSpectrumFromArtefact reads it from
// invert's artefact: the estimation window, chart or not, the floor's shape 1 / (|H|^2 G).
inline fit::InputSpectrum InputOf(const Channel& ch, const spectral::PsdResult& psd,
                                  const inversion::InversionResult& r) {
  fit::InputSpectrum in;
  in.source = ch.name + ".psd.json";
  in.spectrum = r.track;
  in.window = spectral::PsdOptions{}.window;
  in.chart = ch.format == ChannelFormat::kChart;
  in.noise_shape.resize(r.response_sq.size());
  for (std::size_t k = 0; k < r.response_sq.size(); ++k) {
    in.noise_shape[k] = 1.0 / (r.response_sq[k] * (r.resampling_gain.empty() ? 1.0 : r.resampling_gain[k]));
  }
  in.noise_unit = DensityUnitName(psd.spectrum.value_unit, FrequencyUnit::kCyclesPerMetre);
  return in;
}

// Channels through psd and invert with their defaults (as trackride psd and invert).
inline std::vector<fit::InputSpectrum> InvertChannels(const std::vector<Channel>& channels, const SurveyInfo& survey) {
  std::vector<fit::InputSpectrum> inputs;
  for (const Channel& ch : channels) {
    const spectral::PsdResult psd = spectral::EstimatePsd(ch, {});
    const auto h = inversion::MakeResponse(ch, survey, std::nullopt);
    const inversion::InversionResult r = inversion::Invert(psd.spectrum, *h, {}, ch.speed_mps, ch.resampling);
    inputs.push_back(InputOf(ch, psd, r));
  }
  return inputs;
}

// A survey run written by synth into dir and read back by ingest: its channels.
inline std::vector<Channel> IngestedChannels(const synth::SurveySpec& spec, const std::filesystem::path& dir) {
  synth::WriteSurvey(spec, dir);
  const ingest::IngestResult r = ingest::IngestSurvey(dir, {});
  std::vector<Channel> out;
  for (const ingest::IngestedChannel& c : r.channels) out.push_back(c.channel);
  return out;
}

// The fit stage on the inverted channels, with the shipped references.
inline FitsArtefact FitChannels(const std::vector<Channel>& channels, const SurveyInfo& survey,
                                const fit::StageOptions& options = {}) {
  static const ReferenceSet refs = LoadReferences(std::filesystem::path(TRACKRIDE_SOURCE_DIR) / "data/references");
  return fit::FitStage(InvertChannels(channels, survey), options, refs, survey);
}

}  // namespace trackride::testing
