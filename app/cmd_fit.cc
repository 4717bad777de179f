// trackride fit: roughness coefficient A and exponent n of each track spectrum of a road.
#include <iostream>

#include "app/cli.h"
#include "app/stage_options.h"
#include "core/output_folder.h"
#include "core/roughness.h"
#include "pipeline/stages.h"

namespace trackride::app {
namespace {

int RunFit(const std::vector<std::string>& args) {
  return RunGuarded("fit", [&] {
    CommandLine cl("fit", "INVERT_DIR --out DIR [options]",
                   "Fits S(Omega) = A / Omega^n (thesis eq 3.32), or the broken law of eq 3.33, to each\n"
                   "track spectrum written by trackride invert, by the Whittle likelihood over a band of\n"
                   "unmasked bins, with 95 % intervals and a goodness of fit; estimates lateral alignment\n"
                   "from cross-level where it was not measured (marked estimated); compares each fit with\n"
                   "the reference tracks. Writes DIR/fits.json and DIR/index.json (docs/formats.md,\n"
                   "method in docs/fit.md). Omega in cycles/m, A in m^2 (cycles/m)^(n-1).");
    cl.options.add_options()
        ("input", po::value<std::string>()->required(), "folder written by trackride invert")
        ("out", po::value<std::string>()->required(), "output folder: created, or replaced as a whole if trackride wrote it "
         "(docs/output-folders.md)");
    AddFitOptions(cl.options);
    cl.AddPositional("input", "INVERT_DIR");
    if (!cl.Parse(args)) return 0;
    const fit::StageOptions o = FitOptionsFrom(cl.values);  // validated: a bad option is exit 2 at once
    const std::filesystem::path in_dir = cl.values["input"].as<std::string>();
    const std::filesystem::path out_dir = cl.values["out"].as<std::string>();
    const std::filesystem::path references = ReferencesFrom(cl.values);
    OutputFolder folder(out_dir, {in_dir, references});
    const FitsArtefact fits =
        WithOptionNames(FitOptionNames(), [&] { return pipeline::FitFolderStage(in_dir, o, references, folder); });
    folder.Commit();
    const std::string name = kFitsFileName;

    for (const RoughnessFit& f : fits.fits) std::cout << f.BriefReport() << '\n';
    for (const std::string& w : fits.warnings) std::cout << "warning: " << w << '\n';
    std::cout << "wrote " << fits.fits.size() << " fit(s) to " << (out_dir / name).string() << '\n';
    return 0;
  });
}

const bool kFitRegistered = RegisterCommand(
    {"fit", "fit roughness A and n (with 95 % intervals) to track spectra; compare with references",
     40, RunFit});

}  // namespace
}  // namespace trackride::app
