// trackride synth: writes a synthetic survey run with a known track spectrum (synth/synth.h).
#include <charconv>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <iostream>
#include <string>
#include <vector>

#include "app/cli.h"
#include "core/artefact.h"
#include "core/error.h"
#include "core/output_folder.h"
#include "synth/synth.h"

namespace trackride::app {
namespace {

// The seed as given on the command line: decimal digits only (no sign), at most 2^63 - 1, the
// range a TOML spec's `seed` can hold.
std::uint64_t ParseSeed(const std::string& text) {
  std::uint64_t seed = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, seed);
  if (text.empty() || text.front() == '-' || ec != std::errc() || ptr != end ||
      seed > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) {
    throw OptionError("--seed", "expected an integer in [0, 9223372036854775807], got \"" + text + "\"");
  }
  return seed;
}

int RunSynth(const std::vector<std::string>& args) {
  return RunGuarded("synth", [&] {
    CommandLine cl("synth", "SPEC.toml --out DIR [--seed N]",
                   "Writes a survey run (survey.toml, one CSV per channel as a chart digitiser or a "
                   "logger would\nwrite it, truth.json) whose track irregularities have the one-sided "
                   "spectra S = A / Omega^n\nstated in SPEC.toml (Omega in cycles/m), read through "
                   "each channel's instrument geometry.\nThe same spec and seed give the same bytes. "
                   "Spec keys and truth.json fields: docs/synth.md.");
    cl.options.add_options()
        ("spec", po::value<std::string>()->required(),
         "synthesis spec (TOML): [survey], seed, and one [[channel]] per record")
        ("out", po::value<std::string>()->required(),
         "output folder: created, or replaced as a whole if trackride wrote it (docs/output-folders.md)")
        ("seed", po::value<std::string>(),
         "random seed, an integer in [0, 2^63 - 1], overriding the spec's `seed`; default: the "
         "spec's (1 if it has none)");
    cl.AddPositional("spec", "SPEC.toml");
    if (!cl.Parse(args)) return 0;  // --help printed
    const std::filesystem::path spec_path = cl.values["spec"].as<std::string>();
    const std::filesystem::path out = cl.values["out"].as<std::string>();
    OutputFolder folder(out, {spec_path});
    synth::SurveySpec spec = synth::ReadSurveySpec(spec_path);
    if (cl.values.count("seed")) spec.seed = ParseSeed(cl.values["seed"].as<std::string>());
    // Provenance names the spec by its file name only: no absolute paths in artefacts.
    const Provenance provenance{
        .command = "synth",
        .options = Json{{"spec", spec_path.filename().string()}, {"seed", spec.seed}},
        .inputs = {InputFile{.path = spec_path.filename().string(), .sha256 = Sha256File(spec_path)}}};
    folder.SetWriteBasis(provenance);
    const std::vector<std::string> files = synth::WriteSurvey(spec, folder.staging(), ToJson(provenance));
    folder.Commit();
    std::cout << "trackride synth: wrote survey run " << (out / "survey.toml").string() << " ("
              << spec.channels.size() << " channel" << (spec.channels.size() == 1 ? "" : "s")
              << ", seed " << spec.seed << "):";
    for (const auto& f : files) std::cout << ' ' << f;
    std::cout << '\n';
    return 0;
  });
}

const bool kSynthRegistered = RegisterCommand(
    {"synth", "write a synthetic survey run with a known track spectrum", 15, RunSynth});

}  // namespace
}  // namespace trackride::app
