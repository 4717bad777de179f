// trackride invert: track spectra from measured ones through each instrument's response.
#include <iostream>
#include <sstream>

#include "app/batch.h"
#include "app/cli.h"
#include "app/stage_options.h"
#include "pipeline/stages.h"

namespace trackride::app {
namespace {

int RunInvert(const std::vector<std::string>& args) {
  return RunGuarded("invert", [&] {
    CommandLine cl("invert", "PSD_DIR --out DIR [options]",
                   "The track's own spectrum S_track = S_measured / |H|^2 (eq 3.7) of every spectrum of a\n"
                   "psd output folder, through its instrument's response (mid-chord, tilt, gradient, axle\n"
                   "accelerometer, direct). Bins at or near a zero of H are masked, never divided. Output\n"
                   "in m^2/(cycles/m), with the measured density, |H|^2 and the mask beside it.");
    cl.options.add_options()
        ("input", po::value<std::string>()->required(), "folder written by trackride psd")
        ("out", po::value<std::string>()->required(), "output folder: created, or replaced as a whole if trackride wrote it "
         "(docs/output-folders.md)");
    AddInvertOptions(cl.options);
    AddDataFormatOption(cl.options);
    cl.AddPositional("input", "PSD_DIR");
    if (!cl.Parse(args)) return 0;
    inversion::InversionOptions options = InvertOptionsFrom(cl.values);
    options.data_format = DataFormatFrom(cl.values);
    const std::filesystem::path in = cl.values["input"].as<std::string>();
    const std::filesystem::path out = cl.values["out"].as<std::string>();
    OutputFolder folder(out, {in});
    std::ostringstream warnings;
    const OptionNames names = InvertOptionNames();
    const pipeline::BatchOutcome r =
        WithOptionNames(names, [&] { return pipeline::InvertStage(in, options, folder, &std::cout, &warnings); });
    std::istringstream lines(warnings.str());
    for (std::string line; std::getline(lines, line);) std::cerr << "trackride invert: " << line << '\n';
    return FinishBatch("invert", "spectra", r, folder, out, names);
  });
}

const bool kInvertRegistered = RegisterCommand(
    {"invert", "track spectra from measured ones through the instrument response", 30, RunInvert});

}  // namespace
}  // namespace trackride::app
