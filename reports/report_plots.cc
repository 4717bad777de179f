// The evidence sections of report.html, each with its plots: track spectra with the fitted law
// and references (4), ride and wheels at the permissible speed (5), A_max(V) (6), and the
// kinematic scans along the chainage (7). Axes are log-log where the thesis plots spectra and
// ride limits logarithmically (Fig 3.10-3.14, 4.1-4.2, 6.14).
#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "core/spectrum_columns.h"
#include "core/units.h"
#include "reports/html.h"
#include "reports/report_page.h"

namespace trackride::reports {
namespace {

constexpr char kDataColour[] = "#1f4e9c";
constexpr char kDataFill[] = "rgba(31,78,156,0.14)";
constexpr char kMaskedFill[] = "rgba(200,0,32,0.16)";
constexpr char kLawColour[] = "#000000";
constexpr char kLawFill[] = "rgba(0,0,0,0.13)";
constexpr char kExceedFill[] = "rgba(200,0,32,0.28)";
constexpr char kGapFill[] = "rgba(120,120,120,0.22)";
constexpr const char* kPalette[] = {"#1f4e9c", "#c2185b", "#2e7d32", "#ef6c00",
                                    "#6a1b9a", "#00838f", "#5d4037", "#9e9d24"};

std::string Colour(std::size_t i) { return kPalette[i % std::size(kPalette)]; }

// n points from lo to hi, evenly on a log axis.
std::vector<double> LogGrid(double lo, double hi, int n) {
  std::vector<double> g;
  for (int i = 0; i < n; ++i) g.push_back(lo * std::pow(hi / lo, static_cast<double>(i) / (n - 1)));
  return g;
}

Json Axis(const std::string& label, bool log, double min = NAN, double max = NAN) {
  Json a{{"label", label}, {"log", log}};
  if (std::isfinite(min)) a["min"] = PlotValue(min);
  if (std::isfinite(max)) a["max"] = PlotValue(max);
  return a;
}

Json Line(const std::string& label, const std::string& colour, Json data, double width = 1.5,
          std::vector<int> dash = {}) {
  Json s{{"kind", "line"},
         {"label", label},
         {"color", colour},
         {"width", width},
         {"data", std::move(data)}};
  if (!dash.empty()) s["dash"] = dash;
  return s;
}

Json Points(const std::string& label, const std::string& colour, Json data,
            const std::string& marker = "circle", bool hollow = false, double radius = 2.5) {
  return Json{{"kind", "points"}, {"label", label},   {"color", colour}, {"data", std::move(data)},
              {"marker", marker}, {"hollow", hollow}, {"radius", radius}};
}

Json Band(const std::string& label, const std::string& fill, Json lower, Json upper) {
  return Json{{"kind", "band"},
              {"label", label},
              {"color", fill},
              {"fill", fill},
              {"lower", std::move(lower)},
              {"upper", std::move(upper)}};
}

Json LegendEntry(const std::string& label, const std::string& fill) {
  return Json{{"kind", "legend"}, {"label", label}, {"color", fill}, {"fill", fill}};
}

const SpectrumColumn* Column(const SpectrumArtefact& a, const std::string& name) {
  for (const SpectrumColumn& c : a.extra_columns) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

std::string InstrumentName(const SpectrumArtefact& a) {
  return std::string(trackride::InstrumentName(a.channel.instrument));
}

// ---------------------------------------------------------------------------------------------
// 4 Track spectra

Json MeasuredSpec(const SpectrumArtefact& m) {
  const Spectrum& s = m.spectrum;
  const bool hz = s.frequency_unit == FrequencyUnit::kHertz;
  Json line = Json::array(), lo = Json::array(), hi = Json::array(), stripes = Json::array();
  for (std::size_t k = 0; k < s.frequency.size(); ++k) {
    const double f = s.frequency[k];
    if (!(f > 0)) continue;
    if (s.masked[k]) {
      stripes.push_back({{"from", PlotValue(f - s.bin_width / 2)},
                         {"to", PlotValue(f + s.bin_width / 2)},
                         {"color", kMaskedFill}});
      continue;
    }
    if (!(s.density[k] > 0)) continue;
    line.push_back(PlotPoint(f, s.density[k]));
    if (!s.lower.empty() && s.lower[k] > 0 && s.upper[k] > 0) {
      lo.push_back(PlotPoint(f, s.lower[k]));
      hi.push_back(PlotPoint(f, s.upper[k]));
    }
  }
  Json series = Json::array();
  if (!lo.empty())
    series.push_back(
        Band(Num(s.confidence_level * 100, 3) + " % \u03c7\u00b2 limits", kDataFill, lo, hi));
  series.push_back(Line("measured PSD", kDataColour, line, 1.2));
  if (!stripes.empty()) series.push_back(LegendEntry("masked bin", kMaskedFill));
  return Json{
      {"x", Axis(hz ? "frequency f [Hz]" : "spatial frequency \u03a9 [cycles/m]", true)},
      {"y", Axis("S [" + UnitText(DensityUnitName(s.value_unit, s.frequency_unit)) + "]", true)},
      {"series", series},
      {"stripes", stripes}};
}

std::string FamilyOf(const std::string& id) {
  if (id.rfind("thesis-", 0) == 0) return "thesis";
  if (id.rfind("fra-", 0) == 0) return "fra";
  return "table";  // Table 3.1: BR and newly laid NCB track at n = 3
}

std::string ReferenceColour(const std::string& family, int index) {
  static constexpr const char* kThesis[] = {"#1b5e20", "#43a047", "#7cb342", "#00897b", "#2e7d32"};
  static constexpr const char* kTable[] = {"#6a1b9a", "#ab47bc", "#4527a0"};
  static constexpr const char* kFra[] = {"#bf360c", "#d84315", "#e65100",
                                         "#f57c00", "#fb8c00", "#ffa726"};
  if (family == "thesis") return kThesis[index % std::size(kThesis)];
  if (family == "table") return kTable[index % std::size(kTable)];
  return kFra[index % std::size(kFra)];
}

const ReferenceSpectrum* Curve(const ProcessedSurvey& p, const std::string& id) {
  for (const ReferenceSpectrum& c : p.references.curves) {
    if (c.id == id) return &c;
  }
  return nullptr;
}

// Whether the bin at w was one the fit used: in its residuals where it has them (a bin-width
// apart at most a rounding), else inside its range of bins.
bool Fitted(const RoughnessFit& f, double w, double bin_width) {
  if (f.residuals.empty()) return w >= f.bins_cpm[0] && w <= f.bins_cpm[1];
  return std::any_of(f.residuals.begin(), f.residuals.end(),
                     [&](const FitBin& b) { return std::fabs(b.omega_cpm - w) < bin_width / 4; });
}

Json TrackSpec(const ProcessedSurvey& p, const RoughnessFit& f, const SpectrumArtefact* t,
               std::string& mask_text) {
  Json series = Json::array(), stripes = Json::array();
  double lo = f.bins_cpm[0], hi = f.bins_cpm[1];
  if (t != nullptr) {
    const Spectrum& s = t->spectrum;
    Json in = Json::array(), out = Json::array(), clo = Json::array(), chi = Json::array();
    const SpectrumColumn* reason = Column(*t, kMaskReasonColumn);
    std::map<int, int> reasons;
    int masked = 0;
    for (std::size_t k = 0; k < s.frequency.size(); ++k) {
      const double w = s.frequency[k];
      if (!(w > 0)) continue;
      lo = std::min(lo, w);
      hi = std::max(hi, w);
      if (s.masked[k]) {
        ++masked;
        if (reason != nullptr) {
          const int bits = static_cast<int>(reason->values[k]);
          for (const MaskReason b : kMaskReasons) {
            if (bits & b) ++reasons[b];
          }
        }
        stripes.push_back({{"from", PlotValue(w - s.bin_width / 2)},
                           {"to", PlotValue(w + s.bin_width / 2)},
                           {"color", kMaskedFill}});
        continue;
      }
      if (!(s.density[k] > 0)) continue;
      (Fitted(f, w, s.bin_width) ? in : out).push_back(PlotPoint(w, s.density[k]));
      if (!s.lower.empty() && s.lower[k] > 0) {
        clo.push_back(PlotPoint(w, s.lower[k]));
        chi.push_back(PlotPoint(w, s.upper[k]));
      }
    }
    if (!clo.empty())
      series.push_back(Band("95 % \u03c7\u00b2 limits of each bin", kDataFill, clo, chi));
    series.push_back(
        Points("track spectrum, bins the fit used", kDataColour, in, "circle", false, 2));
    if (!out.empty())
      series.push_back(Points("track spectrum, bins outside the fit's band", kDataColour, out,
                              "circle", true, 2));
    if (masked > 0) {
      series.push_back(LegendEntry("masked bin (not divided)", kMaskedFill));
      static const std::map<int, const char*> kWhy = {
          {kMaskedInMeasured, "masked in the measured spectrum"},
          {kNearZero, "near a zero of the instrument's response"},
          {kBelowWaterLevel, "outside the water level"},
          {kResamplingBelowWaterLevel,
           "where the chart's resampling gain is below the water level"}};
      mask_text = std::to_string(masked) + " bin" + (masked == 1 ? "" : "s") + " masked";
      std::string why;
      for (const auto& [bit, n] : reasons) {
        why +=
            (why.empty() ? "" : ", ") + std::string(kWhy.at(bit)) + " (" + std::to_string(n) + ")";
      }
      if (!why.empty()) mask_text += ", for being " + why + "; a bin may have several reasons";
      const Json zeros =
          t->estimation.value("inversion", Json::object()).value("zeros_cpm", Json::array());
      if (!zeros.empty()) {
        std::string z;
        for (const Json& v : zeros) z += (z.empty() ? "" : ", ") + Num(AsNumber(v));
        mask_text += " (zeros of H at " + z + " cycles/m)";
      }
    }
  }
  // The law over the bins it was fitted to, with the 95 % interval of A.
  const auto shape = [&](double w) {
    return RoughnessShape(f.law, f.n, f.break_cpm.value_or(0), w);
  };
  Json law = Json::array(), blo = Json::array(), bhi = Json::array();
  for (double w : LogGrid(f.bins_cpm[0], f.bins_cpm[1], 80)) {
    law.push_back(PlotPoint(w, f.a * shape(w)));
    blo.push_back(PlotPoint(w, f.a_ci95[0] * shape(w)));
    bhi.push_back(PlotPoint(w, f.a_ci95[1] * shape(w)));
  }
  series.push_back(Band("95 % interval of A", kLawFill, blo, bhi));
  series.push_back(
      Line(std::string(f.estimated ? "estimated law" : "fitted law") + ", A = " + SciText(f.a),
           kLawColour, law, 2));
  if (f.noise_floor && f.noise_floor->used && !f.residuals.empty()) {
    // The model fitted to each bin, law and floor together (residuals.csv).
    Json model = Json::array();
    for (const FitBin& b : f.residuals) model.push_back(PlotPoint(b.omega_cpm, b.model));
    series.push_back(Line("fitted law + reading-noise floor", "#555555", model, 1.2, {5, 3}));
  }
  std::map<std::string, int> family_count;
  for (const ReferenceComparison& c : f.comparisons) {
    const ReferenceSpectrum* r = Curve(p, c.id);
    if (r == nullptr) continue;
    const std::string family = FamilyOf(c.id);
    Json data = Json::array();
    for (double w : LogGrid(lo, hi, 60)) data.push_back(PlotPoint(w, r->DensityAt(w)));
    std::string label = r->label;
    if (c.comparable) label += ": fit / ref " + Num(c.ratio, 3);
    const bool doubtful = !r->confirmed || r->estimate;
    series.push_back(Line(label, ReferenceColour(family, family_count[family]++), data, 1,
                          doubtful ? std::vector<int>{2, 3} : std::vector<int>{6, 3}));
  }
  return Json{{"x", Axis("spatial frequency \u03a9 [cycles/m]", true)},
              {"y", Axis("S [m\u00b2/(cycles/m)]", true)},
              {"series", series},
              {"stripes", stripes}};
}

std::string FitTable(const RoughnessFit& f) {
  std::string h = "<table class=\"facts compact\">";
  const auto row = [&](const std::string& k, const std::string& v) {
    h += "<tr><th>" + k + "</th><td>" + v + "</td></tr>";
  };
  std::string law =
      f.law == RoughnessLaw::kBroken
          ? "S(\u03a9) = A/\u03a9<sup>2</sup> to \u03a9<sub>c</sub> = " +
                Num(f.break_cpm.value_or(NAN)) +
                " cycles/m, A\u03a9<sub>c</sub><sup>2</sup>/\u03a9<sup>4</sup> above (eq 3.33)"
          : "S(\u03a9) = A/\u03a9<sup>n</sup>, n = " + Num(f.n) + " (" +
                std::string(ExponentModeName(f.exponent_mode)) + ") (eq 3.32)";
  row("Law", law + "<br><span class=\"small\">" + Esc(f.method) + "</span>");
  row("A", SciHtml(f.a) + " " + UnitHtml(f.AUnit()) + "; 95 % interval " + SciHtml(f.a_ci95[0]) +
               " to " + SciHtml(f.a_ci95[1]) + " <span class=\"small\">(" + Esc(f.a_ci_method) +
               ")</span>");
  if (f.n_ci95) row("n, 95 % interval", Num((*f.n_ci95)[0]) + " to " + Num((*f.n_ci95)[1]));
  if (f.break_ci95)
    row("\u03a9<sub>c</sub>, 95 % interval",
        Num((*f.break_ci95)[0]) + " to " + Num((*f.break_ci95)[1]) + " cycles/m");
  if (f.estimated) {
    row("Estimate", FlagBadge("ESTIMATED") + " " + Num(f.estimate_factor) + " \u00d7 the A of " +
                        Esc(QuantityText(f.estimated_from)) +
                        " (thesis §3.4): not a measurement of this road");
  } else {
    row("Bins used", Num(f.bins_cpm[0]) + " to " + Num(f.bins_cpm[1]) +
                         " cycles/m: " + std::to_string(f.bins) + " bins, " + Num(f.dof, 6) +
                         " degrees of freedom (divided by " + Num(f.bin_variance_inflation) +
                         " for the window's correlation of neighbouring bins)");
    const GoodnessOfFit& g = f.goodness;
    row("Goodness of fit", "dispersion " + Num(g.dispersion_index, 3) +
                               " (1 under the law); Kolmogorov\u2013Smirnov p " +
                               Num(g.ks_p_value, 3) + "; lag-1 residual correlation " +
                               Num(g.residual_lag1_correlation, 3) + "; " +
                               Num(100 * g.fraction_outside_90, 3) +
                               " % of bins outside the central 90 % (10 % expected)");
  }
  if (f.noise_floor) {
    const NoiseFloorTest& nf = *f.noise_floor;
    const auto fit = [&](double n, double a, const std::array<double, 2>& ci) {
      return "n = " + Num(n) + ", A = " + SciHtml(a) + " (" + SciHtml(ci[0]) + " to " +
             SciHtml(ci[1]) + ")";
    };
    row("Reading-noise floor",
        std::string(nf.used ? "used" : "tried, not used") + " (" +
            Esc(kNoiseFloorTestRuleNames.Name(nf.rule)) + "): likelihood ratio " +
            Num(nf.likelihood_ratio, 3) +
            (nf.rule == NoiseFloorTestRule::kAuto ? " against " + Num(nf.threshold, 4)
                                                  : std::string()) +
            "; N = " + SciHtml(nf.density) + " " + UnitHtml(nf.unit) + ", " +
            Num(100 * nf.share_top, 3) +
            " % of the model at the top bin.<br><span class=\"small\">With the floor " +
            fit(nf.n_with, nf.a_with, nf.a_ci95_with) + "; without it " +
            fit(nf.n_without, nf.a_without, nf.a_ci95_without) + ".</span>");
  }
  if (f.content_edge) {
    const ContentEdge& e = *f.content_edge;
    row("Top of the band",
        std::string(e.applied ? "stopped at " : "a content edge found at ") + Num(e.top_cpm) +
            " cycles/m: above it the spectrum falls below the law (A above / A below " +
            Num(e.tail_ratio, 3) + ", p " + Num(e.p_value, 3) + ")");
  }
  if (!f.estimated) {
    const GoodnessOfFit& g = f.goodness;
    row("Verdict's tests", "normal-score dispersion " + Num(g.normal_score_dispersion, 3) +
                               " (1 under the law, p above " + Num(g.dispersion_p_above, 3) +
                               "); " + Esc(ShapeTestName(g.shape_test)) + " score " +
                               Num(g.shape_score, 3) + " (p " + Num(g.shape_p_value, 3) +
                               "); largest departure at " + Num(g.largest_departure_cpm) +
                               " cycles/m (\u00d7" + Num(g.largest_departure_ratio, 3) +
                               "); verdict p " + Num(g.verdict_p_value, 3));
  }
  std::string verdict = "<span class=\"verdict-" + std::string(FitQualityName(f.quality)) + "\">" +
                        std::string(FitQualityName(f.quality)) + "</span>";
  for (const std::string& r : f.quality_reasons) verdict += "; " + Esc(r);
  if (f.quality != FitQuality::kGood && f.quality_reasons.empty())
    verdict += " (the fit states no reason)";
  row("Verdict", verdict);
  std::string plausibility = f.plausible
                                 ? std::string("plausible")
                                 : FlagBadge("IMPLAUSIBLE") + " " + Esc(f.plausibility_note);
  if (f.plausibility_factor > 0 && !f.reference_band_ratios.empty()) {
    const auto [lo, hi] =
        std::minmax_element(f.reference_band_ratios.begin(), f.reference_band_ratios.end(),
                            [](const auto& a, const auto& b) { return a.second < b.second; });
    plausibility += ": the fitted spectrum is " + SciHtml(lo->second) + " to " +
                    SciHtml(hi->second) +
                    " \u00d7 the reference tracks over its bins (implausible beyond \u00d7" +
                    Num(f.plausibility_factor) + " of all of them)";
  } else if (f.plausibility_factor == 0) {
    plausibility += " (not assessed: no reference track of this quantity)";
  }
  row("Plausibility", plausibility);
  if (!f.notes.empty()) {
    std::string notes;
    for (const std::string& n : f.notes) notes += "<li>" + Esc(n) + "</li>";
    row("Notes", "<ul class=\"findings small\">" + notes + "</ul>");
  }
  return h + "</table>\n";
}

std::string ComparisonTable(const RoughnessFit& f) {
  if (f.comparisons.empty()) return "";
  std::string h =
      "<table class=\"compact\"><tr><th>Reference track</th><th class=\"num\">A<sub>ref</sub> on "
      "this law</th>"
      "<th class=\"num\">A / A<sub>ref</sub></th><th>Comparison</th></tr>";
  for (const ReferenceComparison& c : f.comparisons) {
    std::string label = Esc(c.label);
    if (!c.confirmed) label += " <span class=\"flag caution\">UNCONFIRMED</span>";
    if (c.estimate) label += " <span class=\"flag caution\">ESTIMATE</span>";
    h += "<tr><td>" + label + "<br><span class=\"small\">" + Esc(c.citation) +
         "</span></td><td class=\"num\">" + (c.comparable ? SciHtml(c.a_reference) : "\u2013") +
         "</td><td class=\"num\">" + (c.comparable ? Num(c.ratio, 3) : "\u2013") +
         "</td><td class=\"small\">" +
         (c.comparable ? "the reference is this law within \u221a" + SciHtml(c.shape_spread) +
                             " over the fit's bins"
                       : "not comparable: its shape departs from the fitted law by \u00d7" +
                             SciHtml(c.shape_spread) + " over the fit's bins") +
         "</td></tr>";
  }
  return h + "</table>\n";
}

// ---------------------------------------------------------------------------------------------
// 5 Ride and wheels

double BoundaryLimit(const Json& ride, const std::string& axis, const std::string& exposure,
                     double f_hz) {
  const Json& exposures = ride["exposures"];
  std::size_t e = exposures.size();
  for (std::size_t i = 0; i < exposures.size(); ++i) {
    if (exposures[i] == exposure) e = i;
  }
  if (e == exposures.size() || !ride.contains(axis)) return NAN;
  const Json& level = ride[axis]["reference_mps2"].at(e);
  if (!level.is_number()) return NAN;
  const double ref = level.get<double>();
  for (const Json& piece : ride[axis]["shape"]) {
    if (f_hz >= Number(piece, "from_hz") && f_hz <= Number(piece, "to_hz")) {
      return ref * std::pow(f_hz / Number(piece, "reference_hz"), Number(piece, "exponent"));
    }
  }
  return NAN;
}

std::array<double, 2> Bands(const ProcessedSurvey& p) {
  const Json o =
      p.speeds["provenance"].value("options", Json::object()).value("bands_hz", Json::array());
  if (o.size() == 2 && o[0].is_number() && o[1].is_number())
    return {o[0].get<double>(), o[1].get<double>()};
  return {1, 20};  // the thesis's plotting range (§2.6.2), the speeds stage's default
}

std::string SpeedOf(const Json& limit) {
  if (limit.value("below_min_speed", false)) return "none";
  return (limit.value("at_max_speed", false) ? "\u2265 " : "") +
         Fixed(Number(limit["speed"], "mph"), 2) + " mph";
}

std::string ClassSpeedLine(const Json& c) {
  if (!c["permissible"].is_object()) return "no speed";
  return "permissible " + SpeedHtml(c["permissible"], c.value("at_max_speed", false));
}

// ---------------------------------------------------------------------------------------------
// 7 Kinematic scans

struct RecordDisplay {
  double factor = 1;
  std::string label;
};

RecordDisplay DisplayOf(const Channel& c) {
  const double kDeg = 180 / kPi;
  const std::string q = QuantityText(std::string(QuantityName(c.quantity)));
  switch (c.instrument) {
    case Instrument::kTilt:
      return {kDeg, "roll angle \u03c6 [\u00b0]"};
    case Instrument::kGradient:
      return {kDeg, "gradient \u03b8 [\u00b0]"};
    case Instrument::kMidChord:
      return {1e3, "mid-chord versine [mm]"};
    case Instrument::kAxleAccelerometer:
      return {1, "axle acceleration [m/s\u00b2]"};
    case Instrument::kDirect:
      break;
  }
  return {1e3, q + " [mm]"};
}

// The record along the chainage, each segment apart (a null between them), thinned to the
// least and greatest value of each run of samples where it has more points than a plot can show.
Json RecordSeries(const Channel& c, double factor) {
  std::size_t total = 0;
  for (const Segment& s : c.segments) total += s.values.size();
  const std::size_t run = std::max<std::size_t>(1, total / 3000);
  Json data = Json::array();
  for (const Segment& s : c.segments) {
    if (!data.empty()) data.push_back(Json::array({PlotValue(s.start_m), nullptr}));
    for (std::size_t i = 0; i < s.values.size(); i += run) {
      const std::size_t end = std::min(s.values.size(), i + run);
      if (run == 1) {
        data.push_back(
            PlotPoint(s.start_m + static_cast<double>(i) * c.spacing_m, s.values[i] * factor));
        continue;
      }
      std::size_t lo = i, hi = i;
      for (std::size_t j = i; j < end; ++j) {
        if (s.values[j] < s.values[lo]) lo = j;
        if (s.values[j] > s.values[hi]) hi = j;
      }
      for (std::size_t j : {std::min(lo, hi), std::max(lo, hi)}) {
        data.push_back(
            PlotPoint(s.start_m + static_cast<double>(j) * c.spacing_m, s.values[j] * factor));
      }
    }
  }
  return data;
}

// The first or last chainage of a record [m].
double Chainage(const Channel& c, bool last) {
  const Segment& s = last ? c.segments.back() : c.segments.front();
  return last ? s.start_m + static_cast<double>(s.values.size() - 1) * c.spacing_m : s.start_m;
}

std::string MetresPerDegreeText(double rad_per_m) {
  return rad_per_m > 0 ? "1\u00b0 in " + Fixed(kPi / 180 / rad_per_m, 2) + " m" : "none";
}

}  // namespace

void TrackSpectraSection(const ProcessedSurvey& p, Page& page) {
  page.html +=
      "<section id=\"spectra\" class=\"major\"><h2>4 Track spectra and the fitted roughness</h2>\n"
      "<p class=\"small\">For each channel: what the instrument recorded (its one-sided PSD with "
      "95 % "
      "\u03c7\u00b2 limits), then the track's own spectrum after the instrument's response was "
      "divided out, "
      "with the bins that could not be divided (masked) shown as red stripes, the fitted law with "
      "the 95 % "
      "interval of A, and the reference tracks the fit was compared with (thesis mine values "
      "green, Table "
      "3.1 BR and NCB values purple, US FRA classes orange; dotted: an estimate or an UNCONFIRMED "
      "value). "
      "Log-log axes, as the thesis plots spectra.</p>\n";
  int n = 0;
  std::set<std::string> drawn;
  for (const RoughnessFit& f : p.fits.fits) {
    ++n;
    const SpectrumArtefact* track = nullptr;
    for (std::size_t i = 0; i < p.track.size() && !f.estimated; ++i) {
      if (p.track_items[i] == f.source) track = &p.track[i];
    }
    const SpectrumArtefact* measured = nullptr;
    for (const SpectrumArtefact& m : p.measured) {
      if (track != nullptr && m.channel.name == track->channel.name) measured = &m;
    }
    const std::string q = QuantityText(std::string(QuantityName(f.quantity)));
    std::string head = "4." + std::to_string(n) + " " + Esc(q);
    if (f.estimated) {
      head += " " + FlagBadge("ESTIMATED") + " from " + Esc(QuantityText(f.estimated_from)) + " [" +
              Esc(f.channel) + "]";
    } else {
      head +=
          ", channel " + Esc(f.channel) + (track ? " (" + Esc(InstrumentName(*track)) + ")" : "");
    }
    page.html += "<h3>" + head + "</h3>\n";
    if (measured != nullptr) {
      drawn.insert(measured->channel.name);
      page.Figure("<b>Measured spectrum, channel " + Esc(measured->channel.name) + "</b> (" +
                      Esc(measured->estimation.value("method", "")) + ", " +
                      Esc(measured->estimation.value("window", "")) + " window, " +
                      Num(Number(measured->estimation, "dof")) + " degrees of freedom per bin)",
                  "measured spectrum of " + measured->channel.name, MeasuredSpec(*measured),
                  "short");
    }
    std::string mask_text;
    Json spec = TrackSpec(p, f, track, mask_text);
    page.Figure(
        "<b>" +
            std::string(f.estimated ? "Estimated "
                                    : "Track spectrum, fitted law and references: ") +
            Esc(q) + "</b>" +
            (mask_text.empty() ? "" : "<br><span class=\"small\">" + Esc(mask_text) + "</span>"),
        q + " track spectrum and fitted law" + (f.estimated ? " (estimated)" : ""), std::move(spec),
        "tall");
    page.html += FitTable(f) + ComparisonTable(f);
  }
  for (const SpectrumArtefact& m : p.measured) {
    if (drawn.count(m.channel.name)) continue;
    page.html += "<h3>" + Esc(m.channel.name) +
                 ": not fitted</h3><p class=\"verdict-rejected\">No roughness was fitted "
                 "to this channel's spectrum: it does not enter the speeds.</p>\n";
    page.Figure("<b>Measured spectrum, channel " + Esc(m.channel.name) + "</b>",
                "measured spectrum of " + m.channel.name, MeasuredSpec(m), "short");
  }
  page.html += "</section>\n";
}

namespace {

// The limit of each axis and exposure the occupants are judged on: the limit the criterion
// applied, at each band's nominal centre (speeds.json), or the boundary's shape where the
// artefact does not list the bands. The first solid, the others dashed.
Json BoundarySeries(const std::vector<const Json*>& rides, const Json& ride,
                    const std::array<double, 2>& bands) {
  Json series = Json::array();
  std::set<std::pair<std::string, std::string>> boundaries;
  for (const Json* k : rides) boundaries.insert({k->value("axis", ""), k->value("exposure", "")});
  int dash = 0;
  for (const auto& [axis, exposure] : boundaries) {
    Json line = Json::array();
    for (const Json* k : rides) {
      if (!line.empty() || k->value("axis", "") != axis || k->value("exposure", "") != exposure)
        continue;
      for (const Json& b : (*k)["permissible"].value("bands_at_limit", Json::array())) {
        line.push_back(PlotPoint(Number(b, "nominal_hz"), Number(b, "limit_mps2")));
      }
    }
    if (line.empty()) {
      for (double fr : LogGrid(bands[0], bands[1], 60))
        line.push_back(PlotPoint(fr, BoundaryLimit(ride, axis, exposure, fr)));
    }
    series.push_back(Line("limit " + axis + ", " + exposure, "#000000", line, 1.8,
                          dash++ == 0 ? std::vector<int>{} : std::vector<int>{6, 3}));
  }
  return series;
}

// An occupant's rms in every band at its permissible speed, its governing band, and that band
// at the first failing speed.
void AppendOccupantSeries(const Json& k, const std::string& colour, Json& series) {
  const Json& lim = k["permissible"];
  const Json& at = lim["at_limit"];
  Json rms = Json::array();
  for (const Json& b : lim.value("bands_at_limit", Json::array())) {
    rms.push_back(PlotPoint(Number(b, "nominal_hz"), Number(b, "rms_mps2")));
  }
  if (!rms.empty()) {
    Json line = Line(k.value("name", "") + " at " + SpeedOf(lim), colour, rms, 1.4);
    line["points"] = 2.5;
    series.push_back(std::move(line));
  }
  if (std::isfinite(Number(at, "band_hz")) && !lim.value("below_min_speed", false)) {
    series.push_back(Points(rms.empty() ? k.value("name", "") + " at " + SpeedOf(lim) : "", colour,
                            Json::array({PlotPoint(Number(at, "band_hz"), Number(at, "rms_mps2"))}),
                            "circle", false, 4.5));
  }
  const Json& ff = lim["at_first_failure"];
  if (std::isfinite(Number(ff, "band_hz"))) {
    series.push_back(Points("", colour,
                            Json::array({PlotPoint(Number(ff, "band_hz"), Number(ff, "rms_mps2"))}),
                            "rectRot", true, 5));
  }
}

Json RideSpec(const std::vector<const Json*>& rides, const Json& ride,
              const std::array<double, 2>& bands) {
  Json series = BoundarySeries(rides, ride, bands);
  std::size_t i = 0;
  for (const Json* k : rides) AppendOccupantSeries(*k, Colour(i++), series);
  return Json{
      {"x", Axis("one-third-octave band centre f [Hz]", true, bands[0] * 0.9, bands[1] * 1.1)},
      {"y", Axis("rms acceleration a [m/s\u00b2]", true)},
      {"series", series}};
}

std::string RideRow(const Json& k) {
  const Json& lim = k["permissible"];
  const Json& at = lim["at_limit"];
  const Json& ff = lim["at_first_failure"];
  const auto num = [](const Json& j, const char* key, int digits) {
    const double v = Number(j, key);
    return std::isfinite(v) ? Num(v, digits) : std::string("\u2013");
  };
  return "<tr><td>" + Esc(k.value("name", "")) + "</td><td>" +
         Esc(k.value("axis", "") + ", " + k.value("exposure", "")) + "</td><td class=\"num\">" +
         SpeedOf(lim) + "</td><td class=\"num\">" + num(at, "band_hz", 3) +
         " Hz</td><td class=\"num\">" + num(at, "rms_mps2", 4) +
         " m/s\u00b2</td><td class=\"num\">" + num(at, "limit_mps2", 4) +
         " m/s\u00b2</td><td class=\"num\">" + MarginText(Number(at, "margin")) +
         "</td><td class=\"num\">" +
         (!UnstableText(ff).empty() ? Esc(UnstableText(ff))
          : ff.is_object()          ? num(ff, "rms_mps2", 5) + " / " + num(ff, "limit_mps2", 5) +
                                 " m/s\u00b2 (margin " + MarginText(Number(ff, "margin")) + ")"
                           : std::string("none up to the scan's end")) +
         "</td></tr>";
}

// A table of checks under the header cells `head`, a row each.
std::string ChecksTable(const std::string& head, const std::vector<const Json*>& checks,
                        std::string (*row)(const Json&)) {
  std::string html = "<table class=\"compact\"><tr>" + head + "</tr>";
  for (const Json* k : checks) html += row(*k);
  return html + "</table>\n";
}

std::string WheelRow(const Json& k) {
  const Json& lim = k["permissible"];
  const Json& at = lim["at_limit"];
  const Json& ff = lim["at_first_failure"];
  const bool climb = k.value("criterion", "") == "wheel_climb";
  const char* key = climb ? "q_over_p" : "delta_p_over_p";
  const std::string failure = !UnstableText(ff).empty() ? Esc(UnstableText(ff))
                              : ff.is_object()          ? Num(Number(ff, key), 4) + " against " +
                                                     Num(Number(ff, "limit"), 4) + " (margin " +
                                                     MarginText(Number(ff, "margin")) + ")"
                                               : std::string("none up to the scan's end");
  return "<tr><td>" + Esc(k.value("name", "")) + "</td><td>" +
         (climb ? "wheel climb Q/P" : "wheel lift \u0394P/P") + "</td><td class=\"num\">" +
         SpeedOf(lim) + "</td><td class=\"num\">" + Num(Number(at, "dominant_hz"), 3) +
         " Hz</td><td class=\"num\">" + Num(Number(at, key), 4) + "</td><td class=\"num\">" +
         Num(Number(at, "limit"), 4) + "</td><td class=\"num\">" +
         MarginText(Number(at, "margin")) + "</td><td>" + failure + "</td></tr>";
}

// A class's occupants (ride plot and table) and wheels (table).
void ClassRideAndWheels(const Json& c, const Json& ride, const std::array<double, 2>& bands,
                        Page& page) {
  const std::string name = c["class"].value("name", "");
  page.html +=
      "<h3>" + Esc(name) + " <span class=\"small\">(" + ClassSpeedLine(c) + ")</span></h3>\n";
  std::vector<const Json*> rides, wheels;
  for (const Json& k : c["checks"])
    (k.value("criterion", "") == "ride" ? rides : wheels).push_back(&k);
  if (c["gap"].is_string() && !(rides.empty() && wheels.empty())) {
    page.html += "<p class=\"verdict-rejected\">The class has no speed (" +
                 Esc(c["gap"].get<std::string>()) +
                 "); below are the limits its checks alone would give.</p>\n";
  }
  if (rides.empty() && wheels.empty()) {
    page.html += "<p>No check was evaluated" +
                 (c["gap"].is_string() ? ": " + Esc(c["gap"].get<std::string>()) : std::string()) +
                 ".</p>\n";
    return;
  }
  if (!rides.empty()) {
    page.Figure("<b>Ride of the occupants of " + Esc(name) + " against the ISO 2631 boundary</b>",
                "ride of " + name, RideSpec(rides, ride, bands));
    page.html += ChecksTable(
        "<th>Occupant</th><th>Axis, exposure</th><th class=\"num\">Permissible</th>"
        "<th class=\"num\">Band</th><th class=\"num\">rms</th><th class=\"num\">Limit</th>"
        "<th class=\"num\">Margin</th><th class=\"num\">First failure: rms / limit</th>",
        rides, RideRow);
  }
  if (!wheels.empty()) {
    page.html += ChecksTable(
        "<th>Wheel</th><th>Criterion</th><th class=\"num\">Permissible</th>"
        "<th class=\"num\">Dominant frequency</th><th class=\"num\">Value</th>"
        "<th class=\"num\">Limit</th><th class=\"num\">Margin</th><th>At the first failure</th>",
        wheels, WheelRow);
  }
}

}  // namespace

void RideSection(const ProcessedSurvey& p, Page& page) {
  const Json& ride = p.speeds["criteria"]["ride"];
  const auto bands = Bands(p);
  const double refine = Number(p.speeds["search"], "refine_mph");
  page.html +=
      "<section id=\"ride\" class=\"major\"><h2>5 Ride and wheels at the permissible speed</h2>\n"
      "<p class=\"small\">Each occupant's ride is judged band by band: the rms acceleration in "
      "every "
      "one-third-octave band from " +
      Num(bands[0]) + " to " + Num(bands[1]) +
      " Hz must lie under the ISO 2631 fatigue-decreased proficiency boundary of its axis and "
      "daily "
      "exposure. Lines with dots: each occupant's rms in every band at its permissible speed (at "
      "the conservative roughness), against the limit of each band (black); the large dot is "
      "the governing band, the hollow diamond the same band at the first failing speed, " +
      Num(refine) + " mph faster.</p>\n";
  for (const Json& c : p.speeds["classes"]) ClassRideAndWheels(c, ride, bands, page);
  page.html += "</section>\n";
}

void AmaxSection(const ProcessedSurvey& p, Page& page) {
  const Json& search = p.speeds["search"];
  const double vmin = Number(search, "min_speed_mph"), vmax = Number(search, "max_speed_mph");
  page.html +=
      "<section id=\"amax\"><h2>6 The largest permissible roughness A<sub>max</sub>(V)</h2>\n"
      "<p class=\"small\">For each occupant, the largest A at which the ride is acceptable at each "
      "speed, at the "
      "fitted n (thesis §6.4.3, Fig 6.14): A<sub>max</sub> = A \u00b7 margin\u00b2. The grey band "
      "is the "
      "road's A with its 95 % interval (its top is the A the permissible speed is computed at); "
      "the vertical "
      "line is the class's permissible speed. Where a curve runs below the band the ride is not "
      "acceptable at "
      "that speed.</p>\n";
  for (const Json& c : p.speeds["classes"]) {
    const std::string name = c["class"].value("name", "");
    std::map<std::string, std::vector<const Json*>> by_quantity;
    for (const Json& k : c["checks"]) {
      if (!k.contains("A_max")) continue;
      const Json* in = CheckInput(p, k);
      by_quantity[in ? in->value("quantity", "") : std::string("?")].push_back(&k);
    }
    if (by_quantity.empty()) {
      page.html +=
          "<h3>" + Esc(name) + "</h3><p>No A<sub>max</sub> table: no ride check was evaluated" +
          (c["gap"].is_string() ? ": " + Esc(c["gap"].get<std::string>()) : std::string()) +
          ".</p>\n";
      continue;
    }
    for (const auto& [quantity, checks] : by_quantity) {
      Json series = Json::array();
      std::string unit = checks.front()->at("A_max").value("unit", "");
      const Json* in = CheckInput(p, *checks.front());
      if (in != nullptr) {
        const double a = Number(*in, "A");
        const RoughnessFit* f = FitOf(p, quantity, a);
        const double lo = f ? f->a_ci95[0] : a;
        double hi = a;
        for (const Json& u : in->value("conservative_inputs", Json::array()))
          hi = std::max(hi, u.value("A", a));
        series.push_back(Band("road's A, 95 % interval", kLawFill,
                              Json::array({PlotPoint(vmin, lo), PlotPoint(vmax, lo)}),
                              Json::array({PlotPoint(vmin, hi), PlotPoint(vmax, hi)})));
        series.push_back(Line("road's fitted A = " + SciText(a), kLawColour,
                              Json::array({PlotPoint(vmin, a), PlotPoint(vmax, a)}), 1.5, {4, 3}));
      }
      std::size_t i = 0;
      for (const Json* k : checks) {
        Json data = Json::array();
        for (const Json& r : k->at("A_max")["rows"])
          data.push_back(PlotPoint(Number(r, "speed_mph"), Number(r, "A_max")));
        series.push_back(Line(k->value("name", "") + " (" + k->value("axis", "") + ", " +
                                  k->value("exposure", "") + ")",
                              Colour(i++), data, 1.8));
      }
      Json lines = Json::array();
      if (c["permissible"].is_object()) {
        lines.push_back(
            {{"at", PlotValue(Number(c["permissible"], "mph"))},
             {"color", "#b00020"},
             {"dash", {5, 3}},
             {"label", "permissible " + Fixed(Number(c["permissible"], "mph"), 2) + " mph"}});
      }
      Json x = Axis("speed V [mph]", false, vmin, vmax);
      x["top"] = {{"label", "speed V [km/h]"}, {"factor", 1.609344}};
      page.Figure(
          "<b>A<sub>max</sub>(V), " + Esc(name) + ", " + Esc(QuantityText(quantity)) + "</b>",
          "A_max of " + name + " (" + quantity + ")",
          Json{{"x", x},
               {"y", Axis("A_max [" + UnitText(unit) + "]", true)},
               {"series", series},
               {"lines", lines}});
    }
  }
  page.html += "</section>\n";
}

void KinematicSection(const ProcessedSurvey& p, Page& page) {
  page.html +=
      "<section id=\"kinematic\" class=\"major\"><h2>7 Twist and change of gradient along the "
      "chainage</h2>\n"
      "<p class=\"small\">A vehicle too stiff to follow the track lifts a wheel by its flange "
      "depth (thesis "
      "§4.3.8). The survey record is scanned with a window of each class's wheelbase (twist) or "
      "overhang "
      "(change of gradient); red stripes: stretches over a class's limit, grey stripes: gaps in "
      "the record. "
      "Any stretch over the limit removes the class's speed.</p>\n";
  std::map<std::string, std::vector<std::pair<std::string, const Json*>>> by_channel;
  std::vector<std::string> order, unchecked;
  for (const Json& c : p.speeds["classes"]) {
    const std::string name = c["class"].value("name", "");
    if (c["kinematic"].empty()) unchecked.push_back(name);
    for (const Json& k : c["kinematic"]) {
      const std::string ch = k.value("channel", "");
      if (!by_channel.count(ch)) order.push_back(ch);
      by_channel[ch].push_back({name, &k});
    }
  }
  for (const std::string& ch : order) {
    const auto& scans = by_channel[ch];
    const ChannelArtefact* record = nullptr;
    for (const ChannelArtefact& a : p.channels) {
      if (a.channel.name == ch) record = &a;
    }
    page.html += "<h3>Channel " + Esc(ch) + "</h3>\n";
    bool any_checked = false;
    for (const auto& s : scans) any_checked = any_checked || s.second->value("checked", false);
    if (record != nullptr && any_checked) {
      const RecordDisplay d = DisplayOf(record->channel);
      Json stripes = Json::array(), lines = Json::array(), series = Json::array();
      series.push_back(
          Line("survey record", kDataColour, RecordSeries(record->channel, d.factor), 1));
      for (const Gap& g : record->channel.gaps) {
        stripes.push_back(
            {{"from", PlotValue(g.start_m)}, {"to", PlotValue(g.end_m)}, {"color", kGapFill}});
      }
      if (!record->channel.gaps.empty())
        series.push_back(LegendEntry("gap in the record", kGapFill));
      bool over = false;
      for (const auto& [cls, k] : scans) {
        for (const Json& e : k->value("exceedances", Json::array())) {
          over = true;
          stripes.push_back({{"from", PlotValue(Number(e, "from_m"))},
                             {"to", PlotValue(Number(e, "to_m"))},
                             {"color", kExceedFill}});
          lines.push_back({{"at", PlotValue(Number(e, "peak_at_m"))},
                           {"color", "#b00020"},
                           {"dash", {2, 2}},
                           {"label", "worst window, " + cls}});
        }
      }
      if (over) series.push_back(LegendEntry("over a class's limit", kExceedFill));
      page.Figure("<b>Survey record " + Esc(ch) + " along the chainage</b>",
                  "record " + ch + " along the chainage",
                  Json{{"x", Axis("chainage [m]", false, Chainage(record->channel, false),
                                  Chainage(record->channel, true))},
                       {"y", Axis(d.label, false)},
                       {"series", series},
                       {"stripes", stripes},
                       {"lines", lines}},
                  "short");
    }
    page.html +=
        "<table class=\"compact\"><tr><th>Class</th><th>Check</th><th class=\"num\">Window</th>"
        "<th class=\"num\">Limit</th><th class=\"num\">Worst</th><th class=\"num\">Worst / "
        "limit</th>"
        "<th>Over the limit</th></tr>";
    for (const auto& [cls, k] : scans) {
      const bool twist = k->value("criterion", "") == "twist";
      const bool checked = k->value("checked", false);
      const double limit = Number(*k, "limit_rad_per_m");
      const double worst = Number(*k, "max_rad_per_m");
      std::string over;
      for (const Json& e : k->value("exceedances", Json::array())) {
        over += (over.empty() ? "" : "<br>") + Num(Number(e, "from_m"), 6) + "\u2013" +
                Num(Number(e, "to_m"), 6) + " m, peak " +
                MetresPerDegreeText(Number(e, "peak_rad_per_m")) + " (\u00d7" +
                Num(Number(e, "ratio_to_limit"), 3) + ")";
      }
      if (checked && over.empty()) over = "none";
      if (!over.empty() && over != "none")
        over = "<span class=\"verdict-rejected\">" + over + "</span>";
      page.html +=
          "<tr><td>" + Esc(cls) + "</td><td>" + (twist ? "twist" : "change of gradient") +
          "</td><td class=\"num\">" + Num(Number(*k, "base_m")) + " m</td><td class=\"num\">" +
          MetresPerDegreeText(limit) + "</td><td class=\"num\">" +
          (checked ? MetresPerDegreeText(worst) + " at " + Num(Number(*k, "max_at_m"), 6) + " m"
                   : "not checked") +
          "</td><td class=\"num\">" + (checked ? Num(worst / limit, 3) : "\u2013") + "</td><td>" +
          (checked ? over
                   : "<span class=\"verdict-doubtful\">" + Esc(k->value("note", "")) + "</span>") +
          "</td></tr>";
    }
    page.html += "</table>\n";
    std::set<std::string> notes;
    for (const auto& s : scans) {
      if (s.second->value("checked", false) && !s.second->value("note", "").empty())
        notes.insert(s.second->value("note", ""));
    }
    for (const std::string& n : notes) page.html += "<p class=\"small\">" + Esc(n) + "</p>\n";
  }
  for (const std::string& cls : unchecked) {
    page.html += "<p class=\"verdict-doubtful\">" + Esc(cls) +
                 ": twist and change of gradient not checked (no record "
                 "of the road, or the class gives no geometry).</p>\n";
  }
  page.html += "</section>\n";
}

}  // namespace trackride::reports

namespace trackride::reports {

namespace {

constexpr char kRestrictionFill[] = "rgba(239,108,0,0.22)";

}  // namespace

void ProfileSection(const ProcessedSurvey& p, Page& page) {
  if (!p.speeds.contains("sections")) return;
  const Json& sec = p.speeds["sections"];
  page.html +=
      "<section id=\"profile\"><h2>Speed profile along the road</h2>\n<p class=\"small\">Each "
      "section fitted on its own stretch of the record (a short section has a wide interval), its "
      "permissible speed at the conservative end of that interval. Orange stripes: local "
      "restrictions (below the line speed); red stripes: stretches over a kinematic limit, where "
      "the class may not run; dashed: each class's line speed (docs/speeds.md, "
      "\u201cSections\u201d).</p>\n";
  Json series = Json::array(), stripes = Json::array(), lines = Json::array();
  double x0 = INFINITY, x1 = -INFINITY;
  for (const Json& s : sec["sections"]) {
    x0 = std::min(x0, Number(s, "from_m"));
    x1 = std::max(x1, Number(s, "to_m"));
  }
  const Json& profiles = sec["profiles"];
  bool restricted = false, kinematic = false;
  for (std::size_t k = 0; k < profiles.size(); ++k) {
    const Json& prof = profiles[k];
    Json data = Json::array();
    for (const Json& s : sec["sections"]) {
      const Json& classes = s["classes"];
      const Json* speed = k < classes.size() && classes[k]["permissible"].is_object() ? &classes[k]["permissible"] : nullptr;
      const double v = speed ? Number(*speed, "mph") : (k < classes.size() ? 0.0 : NAN);
      data.push_back(PlotPoint(Number(s, "from_m"), v));
      data.push_back(PlotPoint(Number(s, "to_m"), v));
      data.push_back(PlotPoint(Number(s, "to_m"), NAN));
    }
    series.push_back(Line(prof.value("class", ""), Colour(k), data, 2));
    if (prof["line_speed"].is_object()) {
      const double l = Number(prof["line_speed"], "mph");
      series.push_back(Line(prof.value("class", "") + " line speed", Colour(k),
                            Json::array({PlotPoint(x0, l), PlotPoint(x1, l)}), 1, {6, 4}));
    }
    for (const Json& r : prof["restrictions"]) {
      const bool kin = r.value("kind", "") == "kinematic";
      restricted = restricted || !kin;
      kinematic = kinematic || kin;
      stripes.push_back({{"from", PlotValue(Number(r, "from_m"))},
                         {"to", PlotValue(Number(r, "to_m"))},
                         {"color", kin ? kExceedFill : kRestrictionFill}});
    }
  }
  if (restricted) series.push_back(LegendEntry("local restriction", kRestrictionFill));
  if (kinematic) series.push_back(LegendEntry("over a kinematic limit", kExceedFill));
  page.Figure("<b>Permissible speed along the chainage, by class</b>", "speed profile along the chainage",
              Json{{"x", Axis("chainage [m]", false, x0, x1)},
                   {"y", Axis("permissible speed [mph]", false, 0)},
                   {"series", series},
                   {"stripes", stripes},
                   {"lines", lines}});
  page.html += "<table class=\"compact\"><tr><th>Class</th><th class=\"num\">Line speed</th><th>Restriction</th>"
               "<th class=\"num\">From [m]</th><th class=\"num\">To [m]</th><th class=\"num\">Speed</th>"
               "<th>Governed by</th><th>Sections</th></tr>";
  for (const Json& prof : profiles) {
    const std::string line = prof["line_speed"].is_object() ? SpeedHtml(prof["line_speed"]) : "none";
    if (prof["restrictions"].empty()) {
      page.html += "<tr><td>" + Esc(prof.value("class", "")) + "</td><td class=\"num\">" + line +
                   "</td><td colspan=\"6\">no local restriction</td></tr>";
    }
    for (const Json& r : prof["restrictions"]) {
      std::string names;
      for (const Json& n : r["sections"]) names += (names.empty() ? "" : ", ") + Text(n);
      const std::string kind = r.value("kind", "");
      page.html += "<tr><td>" + Esc(prof.value("class", "")) + "</td><td class=\"num\">" + line + "</td><td>" +
                   Esc(kind) + "</td><td class=\"num\">" + Fixed(Number(r, "from_m"), 1) +
                   "</td><td class=\"num\">" + Fixed(Number(r, "to_m"), 1) + "</td><td class=\"num\">" +
                   (r["speed"].is_object() ? SpeedHtml(r["speed"])
                                           : std::string(kind == "not fitted" ? "unknown" : "none: may not run")) +
                   "</td><td>" + Esc(r.value("governing", "")) + "</td><td>" + Esc(names) + "</td></tr>";
    }
  }
  page.html += "</table>\n<p class=\"small\">Line-speed rule: " +
               Esc(profiles.empty() ? std::string() : profiles[0].value("line_speed_rule", "")) + ".</p>\n</section>\n";
}

}  // namespace trackride::reports
