// trackride psd: one-sided spectral densities of the channels of an ingest output folder.
#include <iostream>

#include "app/batch.h"
#include "app/cli.h"
#include "app/stage_options.h"
#include "pipeline/stages.h"

namespace trackride::app {
namespace {

int RunPsd(const std::vector<std::string>& args) {
  return RunGuarded("psd", [&] {
    CommandLine cl("psd", "INGEST_DIR --out DIR [options]",
                   "One-sided power spectral density of every channel of an ingest output folder\n"
                   "(Welch's method or the thesis's single periodogram), with its degrees of freedom\n"
                   "and chi-square confidence limits. Frequencies in cycles/m (Hz for records logged\n"
                   "by time). Method and defaults: docs/spectral.md.");
    cl.options.add_options()
        ("input", po::value<std::string>()->required(), "folder written by trackride ingest")
        ("out", po::value<std::string>()->required(), "output folder: created, or replaced as a whole if trackride wrote it "
         "(docs/output-folders.md)");
    AddPsdOptions(cl.options);
    AddDataFormatOption(cl.options);
    cl.AddPositional("input", "INGEST_DIR");
    if (!cl.Parse(args)) return 0;
    spectral::PsdOptions options = PsdOptionsFrom(cl.values);
    options.data_format = DataFormatFrom(cl.values);
    const std::filesystem::path in = cl.values["input"].as<std::string>();
    const std::filesystem::path out = cl.values["out"].as<std::string>();
    OutputFolder folder(out, {in});
    const OptionNames names = PsdOptionNames();
    const pipeline::BatchOutcome r =
        WithOptionNames(names, [&] { return pipeline::PsdStage(in, options, folder, &std::cout); });
    return FinishBatch("psd", "channels", r, folder, out, names);
  });
}

const bool kPsdRegistered =
    RegisterCommand({"psd", "one-sided PSD of each channel (Welch or periodogram)", 20, RunPsd});

}  // namespace
}  // namespace trackride::app
