// trackride psd: one-sided spectral densities of the channels of an ingest output folder.
#include <filesystem>
#include <iostream>
#include <optional>

#include "app/batch.h"
#include "app/cli.h"
#include "core/artefact.h"
#include "core/channel_io.h"
#include "core/error.h"
#include "core/spectrum_io.h"
#include "spectral/psd.h"

namespace trackride::app {
namespace {

namespace fs = std::filesystem;

spectral::PsdOptions OptionsFrom(const po::variables_map& v) {
  spectral::PsdOptions o;
  const auto method = spectral::ParseMethod(v["method"].as<std::string>());
  if (!method) throw OptionError("--method", "expected welch | periodogram");
  o.method = *method;
  const auto window = spectral::ParseWindow(v["window"].as<std::string>());
  if (!window) throw OptionError("--window", "expected " + spectral::AllWindowNames());
  o.window = *window;
  const auto detrend = spectral::ParseDetrend(v["detrend"].as<std::string>());
  if (!detrend) throw OptionError("--detrend", "expected " + spectral::AllDetrendNames());
  o.detrend = *detrend;
  const auto axis = spectral::ParseFrequencyAxis(v["frequency"].as<std::string>());
  if (!axis) throw OptionError("--frequency", "expected auto | cpm | hz");
  o.frequency = *axis;
  if (v.count("segment-m")) o.segment_m = v["segment-m"].as<double>();
  if (v.count("segment-samples")) {
    const long long n = v["segment-samples"].as<long long>();
    if (n < 0) throw OptionError("--segment-samples", "expected a positive number of samples");
    o.segment_samples = static_cast<std::size_t>(n);
  }
  o.overlap = v["overlap"].as<double>();
  o.confidence_level = v["confidence"].as<double>();
  o.Validate();
  return o;
}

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
         "(docs/output-folders.md)")
        ("method", po::value<std::string>()->default_value("welch"), "welch | periodogram")
        ("segment-m", po::value<double>(),
         "Welch segment length [m of track] (default 100 m; a shorter record is one tapered segment)")
        ("segment-samples", po::value<long long>(), "Welch segment length [samples], instead of --segment-m")
        ("overlap", po::value<double>()->default_value(0.5), "fraction of a segment overlapping the next, [0, 1)")
        ("window", po::value<std::string>()->default_value("hann"), "rectangular | hann | hamming")
        ("detrend", po::value<std::string>()->default_value("linear"), "per segment: none | mean | linear")
        ("frequency", po::value<std::string>()->default_value("auto"),
         "auto (Hz for a record logged by time, else cycles/m) | cpm | hz")
        ("confidence", po::value<double>()->default_value(0.95, "0.95"), "level of the chi-square limits, (0, 1)");
    cl.positional.add("input", 1);
    if (!cl.Parse(args)) return 0;
    const spectral::PsdOptions options = OptionsFrom(cl.values);
    const fs::path in = cl.values["input"].as<std::string>();
    const fs::path out = cl.values["out"].as<std::string>();
    ItemBatch batch{.command = "psd", .noun = "channel", .nouns = "channels", .one = {}};
    batch.one = [&](const BatchItem& item) {
      const ChannelArtefact ch = ReadChannelItem(item.dir, item.index, item.name);
      if (!InstrumentMeasures(ch.channel.instrument, ch.channel.quantity)) {
        throw InputError({.file = (in / item.name).string(), .field = "channel.instrument"},
                         "instrument " + std::string(InstrumentName(ch.channel.instrument)) +
                             " cannot measure " + std::string(QuantityName(ch.channel.quantity)) +
                             "; it measures " + QuantitiesMeasuredBy(ch.channel.instrument));
      }
      spectral::PsdResult r;
      try {
        r = spectral::EstimatePsd(ch.channel, options);
      } catch (const InputError& e) {  // name the channel's file too
        if (!e.where().file.empty()) throw;
        InputLocation where = e.where();
        where.file = (in / item.name).string();
        throw InputError(where, e.problem());
      }
      SpectrumArtefact a;
      a.survey = ch.survey;
      a.channel = ch.channel;
      a.spectrum = r.spectrum;
      a.estimation = r.estimation;
      a.provenance = ToJson(Provenance{.command = "psd", .options = options.ToJson(), .inputs = item.inputs});
      a.write_id = item.out.write_id();
      const std::string name = WriteSpectrumArtefact(item.out.staging(), a);
      std::cout << "psd: " << ch.channel.name << ": " << r.averages << " segment(s) of " << r.segment_samples
                << " samples, nu = " << FormatDouble(r.dof) << (r.note.empty() ? "" : " (" + r.note + ")") << '\n';
      return name;
    };
    return RunItemBatch(batch, in, "ingest", out, Provenance{.command = "psd", .options = options.ToJson(), .inputs = {}});
  });
}

const bool kRegistered = RegisterCommand({"psd", "one-sided PSD of each channel (Welch or periodogram)", 20, RunPsd});

}  // namespace
}  // namespace trackride::app
