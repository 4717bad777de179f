// trackride fit: roughness coefficient A and exponent n of each track spectrum of a road.
#include <charconv>
#include <iostream>

#include "app/batch.h"
#include "app/cli.h"
#include "core/channel_io.h"
#include "core/output_folder.h"
#include "core/roughness.h"
#include "core/spectrum_io.h"
#include "fit/stage.h"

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
    const fit::StageOptions d;
    cl.options.add_options()
        ("input", po::value<std::string>()->required(), "folder written by trackride invert")
        ("out", po::value<std::string>()->required(), "output folder: created, or replaced as a whole if trackride wrote it "
         "(docs/output-folders.md)")
        ("band-cpm", po::value<std::string>(),
         "fit band LOW,HIGH [cycles/m]; default: every bin above 0; must lie within the spectrum")
        ("n", po::value<std::string>()->default_value(d.n_rule),
         "exponent: 2 | 3 | 4 (fixed), free (continuous ML), select (most likely of 2, 3, 4), or "
         "thesis (cross-level 2, vertical 4, lateral 2, gauge select)")
        ("n-range", po::value<std::string>()->default_value("0.5,6"), "search range of a free n, MIN,MAX")
        ("law", po::value<std::string>()->default_value("power"),
         "power (eq 3.32) | broken (eq 3.33: A/Omega^2 below the break, A Omega_c^2/Omega^4 above)")
        ("break-cpm", po::value<std::string>()->default_value("0.2"),
         "broken law's break Omega_c [cycles/m], or \"fit\" to estimate it inside the band")
        ("min-bins", po::value<int>()->default_value(d.base.min_bins),
         "fewest unmasked bins a band may hold")
        ("bin-variance-inflation", po::value<std::string>()->default_value("auto"),
         "variance of summed adjacent bins relative to independent ones, 1 .. 10 (docs/fit.md); "
         "auto: from the window named in each spectrum's estimation (rectangular 1, hann 1.944, "
         "hamming 1.817; 1 with a note if unknown)")
        ("lateral-factor", po::value<double>()->default_value(d.lateral_factor),
         "lateral alignment A estimated as this x the cross-level A, same n (thesis section 3.4)")
        ("no-lateral-estimate", "do not estimate lateral alignment from cross-level")
        ("references", po::value<std::string>(),
         "folder of reference spectra (*.toml); default: the source tree's data/references")
        ("noise-floor", po::value<std::string>()->default_value(d.noise_floor),
         "a white reading-noise floor with the law: auto (chart channels, power law of fixed or selected n: "
         "used where significant at 1 %, the other fit reported beside), on (always used), off (docs/fit.md)")
        ("comparison-spread", po::value<double>()->default_value(d.comparison_spread),
         "a reference is compared only if it departs from the fitted law by at most this factor "
         "(max/min over the bins)");
    cl.positional.add("input", 1);
    if (!cl.Parse(args)) return 0;

    fit::StageOptions o;
    const auto& v = cl.values;
    if (v.count("band-cpm")) o.base.band_cpm = ParseNumberPair("--band-cpm", v["band-cpm"].as<std::string>());
    o.n_rule = v["n"].as<std::string>();
    const auto range = ParseNumberPair("--n-range", v["n-range"].as<std::string>());
    o.base.n_min = range[0];
    o.base.n_max = range[1];
    const std::string law = v["law"].as<std::string>();
    if (law == "power") o.base.law = RoughnessLaw::kPower;
    else if (law == "broken") o.base.law = RoughnessLaw::kBroken;
    else throw OptionError("--law", "expected power | broken; got \"" + law + "\"");
    const std::string brk = v["break-cpm"].as<std::string>();
    if (brk == "fit") {
      o.base.fit_break = true;
    } else {
      const auto [end, ec] = std::from_chars(brk.data(), brk.data() + brk.size(), o.base.break_cpm);
      if (ec != std::errc() || end != brk.data() + brk.size()) {
        throw OptionError("--break-cpm", "expected a frequency in cycles/m or \"fit\"; got \"" + brk + "\"");
      }
    }
    o.base.min_bins = v["min-bins"].as<int>();
    const std::string inflation = v["bin-variance-inflation"].as<std::string>();
    if (inflation == "auto") {
      o.inflation_from_window = true;
    } else {
      o.inflation_from_window = false;
      const auto [end, ec] = std::from_chars(inflation.data(), inflation.data() + inflation.size(),
                                             o.base.bin_variance_inflation);
      if (ec != std::errc() || end != inflation.data() + inflation.size()) {
        throw OptionError("--bin-variance-inflation", "expected a number 1 .. 10 or auto; got \"" + inflation + "\"");
      }
    }
    o.lateral_factor = v["lateral-factor"].as<double>();
    o.estimate_lateral = v.count("no-lateral-estimate") == 0;
    o.comparison_spread = v["comparison-spread"].as<double>();
    o.noise_floor = v["noise-floor"].as<std::string>();
    o.Validate();  // before reading anything: a bad option is exit 2 at once

    const std::filesystem::path in_dir = v["input"].as<std::string>();
    const std::filesystem::path out_dir = v["out"].as<std::string>();
    const std::filesystem::path ref_dir =
        v.count("references") ? std::filesystem::path(v["references"].as<std::string>()) : fit::DefaultReferenceDir();
    OutputFolder folder(out_dir, {in_dir, ref_dir});
    const fit::ReferenceSet refs = fit::LoadReferences(ref_dir);

    const StageIndex index = ReadStageIndex(in_dir, "invert");
    Provenance prov;
    prov.command = "fit";
    prov.options = o.ToJson();
    std::vector<fit::InputSpectrum> inputs;
    for (const std::string& item : index.items) {
      for (InputFile& f : ArtefactFiles(in_dir, index, item)) prov.inputs.push_back(std::move(f));
      inputs.push_back(fit::InputSpectrumFromArtefact(item, ReadSpectrumItem(in_dir, index, item)));
    }
    if (inputs.empty()) {
      throw InputError({.file = (in_dir / "index.json").string(), .field = "items"},
                       "expected at least one spectrum");
    }
    for (const InputFile& f : refs.files) prov.inputs.push_back({"references/" + f.path, f.sha256});

    FitsArtefact fits = fit::FitStage(inputs, o, refs, index.survey);
    fits.provenance = ToJson(prov);
    folder.SetWriteBasis(prov);
    fits.write_id = folder.write_id();
    const std::string name = WriteFitsArtefact(folder.staging(), fits);
    WriteStageIndex(folder.staging(), {.stage = "fit", .survey = index.survey, .items = {name},
                                       .provenance = fits.provenance, .write_id = folder.write_id()});
    folder.Commit();

    for (const RoughnessFit& f : fits.fits) std::cout << f.BriefReport() << '\n';
    for (const std::string& w : fits.warnings) std::cout << "warning: " << w << '\n';
    std::cout << "wrote " << fits.fits.size() << " fit(s) to " << (out_dir / name).string() << '\n';
    return 0;
  });
}

const bool kRegistered = RegisterCommand(
    {"fit", "fit roughness A and n (with 95 % intervals) to track spectra; compare with references", 40, RunFit});

}  // namespace
}  // namespace trackride::app
