#include "vehicle_response/report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include <Eigen/LU>

#include "core/error.h"
#include "core/physical_ranges.h"
#include "core/units.h"
#include "vehicle_response/catalogue.h"

namespace trackride::vehicle_response {
namespace {

std::string Fixed(double v, int digits) {
  if (!std::isfinite(v)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}
std::string Sci(double v) {
  if (!std::isfinite(v)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3e", v);
  return buf;
}
// A round-off-level quantity: its digits depend on the CPU's libm variant (FMA or not), so the
// generated validation.md gives only the bound, keeping it the same on every machine.
std::string Below(double v, double bound) { return v < bound ? "< " + Sci(bound) : Sci(v); }
// Text for people: about 4 significant digits ("n/a" where undefined); `zero_below` a round-off
// residue on the quantity's scale (a damping ratio or a phase of 1e-17 is 0).
std::string P(double v, double zero_below = 0) { return std::isfinite(v) ? RoundForPeople(v, 4, zero_below) : "n/a"; }
Json Num(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

}  // namespace

void RespondOptions::Validate() const {
  CheckModelSpeed("speed_mps", speed_mps);
  bands.Validate();
  flange.Validate();
}

RespondResult Respond(const Vehicle& v, const LinearSystem& s, const InputSpectrum& input,
                      const RespondOptions& o) {
  o.Validate();
  if (input.quantity() != v.input_quantity) {
    throw ValueError("input", "vehicle \"" + v.name + "\" is driven by " + v.input_quantity +
                                  ", not " + input.quantity());
  }
  RespondResult r;
  r.vehicle = v.name;
  r.input = input.Describe();
  const ModesResult modes = ComputeModes(s, s.SpeedDependent() ? std::optional<double>(o.speed_mps) : std::nullopt);
  if (const auto f = GrowingModeHz(modes)) {
    throw ValueError("speed_mps",
                     "vehicle \"" + v.name + "\" is unstable at " + FormatDouble(o.speed_mps) +
                         " m/s (a mode at " + Fixed(*f, 2) +
                         " Hz grows: hunting, thesis §5.4): it has no steady response");
  }
  const BandGrid grid = MakeResolvingBandGrid(s, o.bands, o.speed_mps, modes);
  Eigen::MatrixXcd h;
  if (!s.flanges.empty() && !o.linear_only) {
    const FlangeResponse fr = SolveFlangeContact(s, grid.freq_hz, o.speed_mps, input, o.flange);
    h = fr.outputs;
    r.flange_contact_solved = true;
    r.flange_max_residual_m = fr.max_residual_m;
    r.flange_max_iterations = fr.max_iterations;
    r.flange_nodes = static_cast<int>(fr.points.size());
    for (const auto& p : fr.points) r.flange_nodes_in_contact += p.contact ? 1 : 0;
  } else {
    const ResponseCache cache(s, grid.freq_hz,
                              s.SpeedDependent() ? std::optional<double>(o.speed_mps) : std::nullopt);
    h = cache.Outputs(o.speed_mps);
    r.min_rcond = cache.min_rcond();
  }
  r.rms = BandRms(s, grid, h, input, o.speed_mps);
  return r;
}

Json ToJson(const RespondResult& r) {
  Json j;
  j["vehicle"] = r.vehicle;
  j["speed"] = {{"m_per_s", r.rms.speed_mps}, {"mph", MpsToMph(r.rms.speed_mps)},
                {"km_per_h", MpsToKmh(r.rms.speed_mps)}};
  j["input"] = r.input;
  j["method"] = "S_qdd(f) = (2 pi f)^4 |H(f)|^2 S_u(f), S_u(f) = S(f/V)/V (eq 2.63, 3.37); "
                "a_rms = sqrt(integral of S_qdd over the band edges) (eq 4.1), composite Simpson";
  Json bands = Json::array();
  for (const Band& b : r.rms.bands) {
    bands.push_back({{"nominal_hz", b.nominal_hz}, {"centre_hz", b.centre_hz},
                     {"lower_hz", b.lower_hz}, {"upper_hz", b.upper_hz}});
  }
  j["bands"] = bands;
  Json outs = Json::array();
  for (const OutputBands& o : r.rms.outputs) {
    Json jo;
    jo["name"] = o.name;
    jo["unit"] = o.unit;
    Json rms = Json::array();
    for (double x : o.rms) rms.push_back(Num(x));
    jo["band_rms"] = rms;
    jo["total_rms"] = Num(o.total_rms);
    if (o.force_n) {
      jo["force"] = {{"newton", *o.force_n},
                     {"method", "sqrt(2) m a_rms over all bands (eq 4.24-4.25, 4.29)"}};
      if (o.force_ratio) jo["force"]["ratio_to_wheel_load"] = *o.force_ratio;
    }
    outs.push_back(jo);
  }
  j["outputs"] = outs;
  Json q;
  if (!r.flange_contact_solved) q["min_rcond"] = r.min_rcond;  // of A(omega) over the band nodes
  if (r.flange_contact_solved) {
    q["flange_contact"] = {{"method", "describing function (eq 5.14 with erratum 8) solved with the response: in closed form without contact, else by Newton's method within a bracket"},
                           {"max_residual_m", r.flange_max_residual_m},
                           {"max_iterations", r.flange_max_iterations},
                           {"nodes_in_contact", r.flange_nodes_in_contact},
                           {"nodes", r.flange_nodes}};
  }
  j["quality"] = q;
  return j;
}

std::string FormatText(const RespondResult& r) {
  std::ostringstream out;
  out << "vehicle " << r.vehicle << " at " << P(MpsToMph(r.rms.speed_mps)) << " mph ("
      << P(MpsToKmh(r.rms.speed_mps)) << " km/h, " << P(r.rms.speed_mps) << " m/s)\n";
  out << "input " << r.input << "\n";
  out << "rms acceleration in one-third-octave bands (eq 2.63, 4.1; base-10 bands, integrated over the band edges)\n";
  out << "band_hz";
  for (const auto& o : r.rms.outputs) out << '\t' << o.name << '[' << o.unit << ']';
  out << '\n';
  for (std::size_t b = 0; b < r.rms.bands.size(); ++b) {
    out << P(r.rms.bands[b].nominal_hz);
    for (const auto& o : r.rms.outputs) out << '\t' << (o.covered[b] ? P(o.rms[b]) : "not-covered");
    out << '\n';
  }
  out << "all";
  for (const auto& o : r.rms.outputs) out << '\t' << P(o.total_rms);
  out << '\n';
  for (const auto& o : r.rms.outputs) {
    if (!o.force_n) continue;
    out << o.name << ": force sqrt(2) m a_rms = " << P(*o.force_n) << " N (eq 4.24-4.29)";
    if (o.force_ratio) out << ", ratio to wheel load = " << P(*o.force_ratio);
    out << '\n';
  }
  if (r.flange_contact_solved) {
    out << "flange contact: describing function solved at " << r.flange_nodes << " frequencies ("
        << r.flange_nodes_in_contact << " in contact), max residual " << P(r.flange_max_residual_m)
        << " m, max iterations " << r.flange_max_iterations << '\n';
  }
  return out.str();
}

TransferTable Transfer(const LinearSystem& s, const FrequencyGridOptions& grid, double v,
                       const InputSpectrum* alignment, const FlangeSolveOptions& o) {
  grid.Validate();
  CheckModelSpeed("speed_mps", v);
  TransferTable t;
  t.vehicle = s.vehicle;
  t.speed_mps = v;
  t.freq_hz = grid.Frequencies();
  for (const auto& out : s.outputs) {
    t.names.push_back(out.name);
    t.units.push_back(out.unit + "/m");
  }
  if (!s.flanges.empty() && alignment != nullptr) {
    t.h = SolveFlangeContact(s, t.freq_hz, v, *alignment, o).outputs;
    t.describing_function = true;
  } else {
    t.h = ResponseCache(s, t.freq_hz, s.SpeedDependent() ? std::optional<double>(v) : std::nullopt).Outputs(v);
  }
  return t;
}

Json ToJson(const TransferTable& t) {
  Json j;
  j["vehicle"] = t.vehicle;
  j["speed"] = {{"m_per_s", t.speed_mps}, {"mph", MpsToMph(t.speed_mps)}, {"km_per_h", MpsToKmh(t.speed_mps)}};
  j["method"] = std::string("H = A^-1 (D + j omega C) T (eq 2.36-2.38), per unit track input at the leading wheel") +
                (t.describing_function ? "; flange contact by the describing function (eq 5.24-5.27)" : "");
  j["frequency_hz"] = t.freq_hz;
  Json outs = Json::array();
  for (std::size_t o = 0; o < t.names.size(); ++o) {
    Json mag = Json::array(), ph = Json::array(), acc = Json::array();
    for (std::size_t k = 0; k < t.freq_hz.size(); ++k) {
      const Complex h = t.h(static_cast<long>(o), static_cast<long>(k));
      const double w = 2 * kPi * t.freq_hz[k];
      mag.push_back(std::abs(h));
      ph.push_back(std::arg(h));
      acc.push_back(w * w * std::abs(h));
    }
    outs.push_back({{"name", t.names[o]}, {"unit", t.units[o]}, {"magnitude", mag}, {"phase_rad", ph},
                    {"acceleration_magnitude", acc}, {"acceleration_unit", t.units[o] == "m/m" ? "(m/s2)/m" : "(rad/s2)/m"}});
  }
  j["outputs"] = outs;
  return j;
}

std::string FormatText(const TransferTable& t) {
  std::ostringstream out;
  out << "vehicle " << t.vehicle << " at " << P(MpsToMph(t.speed_mps)) << " mph (" << P(MpsToKmh(t.speed_mps))
      << " km/h): transfer functions per unit track input (eq 2.38)"
      << (t.describing_function ? ", flange contact by the describing function" : "") << "\nfreq_hz";
  for (std::size_t o = 0; o < t.names.size(); ++o) out << "\t|" << t.names[o] << "|[" << t.units[o] << "]\tphase[rad]";
  out << '\n';
  for (std::size_t k = 0; k < t.freq_hz.size(); ++k) {
    out << P(t.freq_hz[k]);
    for (std::size_t o = 0; o < t.names.size(); ++o) {
      const Complex h = t.h(static_cast<long>(o), static_cast<long>(k));
      out << '\t' << P(std::abs(h)) << '\t' << P(std::arg(h), 1e-9);
    }
    out << '\n';
  }
  return out.str();
}

Json ToJson(const LinearSystem& s, const ModesResult& m, const std::optional<CriticalSpeedResult>& c) {
  Json j;
  j["vehicle"] = s.vehicle;
  j["plane"] = std::string(kPlaneNames.Name(s.plane));
  Json dofs = Json::array();
  for (const Dof& d : s.dofs) dofs.push_back({{"name", d.name}, {"unit", d.unit}});
  j["dofs"] = dofs;
  if (m.speed_mps) j["speed"] = {{"m_per_s", *m.speed_mps}, {"mph", MpsToMph(*m.speed_mps)}, {"km_per_h", MpsToKmh(*m.speed_mps)}};
  j["method"] = "eigenvalues of [[0, I], [-M^-1 K, -M^-1 L]] (eq 5.44-5.46); dominant DOF by kinetic-energy share";
  Json modes = Json::array();
  for (const Mode& md : m.modes) {
    Json jm;
    jm["oscillatory"] = md.oscillatory;
    jm["damped_hz"] = md.oscillatory ? Json(md.damped_hz) : Json(nullptr);
    jm["undamped_hz"] = md.undamped_hz;
    jm["damping_ratio"] = md.damping_ratio;
    jm["eigenvalue_per_s"] = {md.eigenvalue.real(), md.eigenvalue.imag()};
    jm["dominant_dof"] = md.dominant_dof;
    jm["dominant_share"] = md.dominant_share;
    modes.push_back(jm);
  }
  j["modes"] = modes;
  j["quality"] = {{"max_relative_residual", m.max_residual}};
  if (c) {
    j["critical_speed"] = {{"found", c->found},
                           {"m_per_s", c->speed_mps},
                           {"mph", MpsToMph(c->speed_mps)},
                           {"km_per_h", MpsToKmh(c->speed_mps)},
                           {"freq_hz", c->found ? Json(c->freq_hz) : Json(nullptr)},
                           {"bracket_m_per_s", c->bracket_mps},
                           {"iterations", c->iterations},
                           {"scanned_up_to_m_per_s", c->v_max_mps},
                           {"method", "lowest speed where an eigenvalue's real part turns positive (eq 5.38-5.46): geometric scan, then bisection"}};
  }
  return j;
}

std::string FormatText(const LinearSystem& s, const ModesResult& m, const std::optional<CriticalSpeedResult>& c) {
  std::ostringstream out;
  out << "vehicle " << s.vehicle << " (" << kPlaneNames.Name(s.plane) << ", " << s.n() << " DOF)";
  if (m.speed_mps) out << " at " << P(MpsToMph(*m.speed_mps)) << " mph (" << P(MpsToKmh(*m.speed_mps)) << " km/h)";
  out << "\nmodes: eigenvalues of the first-order system (eq 5.44-5.46)\n";
  out << "damped_hz\tundamped_hz\tdamping_ratio\tdominant_dof (share)\n";
  for (const Mode& md : m.modes) {
    out << (md.oscillatory ? P(md.damped_hz) : std::string("overdamped")) << '\t'
        << P(md.undamped_hz) << '\t' << P(md.damping_ratio, 1e-9) << '\t' << md.dominant_dof
        << " (" << P(md.dominant_share) << ")\n";
  }
  out << "max relative residual " << P(m.max_residual) << '\n';
  if (c) {
    if (c->found) {
      out << "critical speed " << P(MpsToMph(c->speed_mps)) << " mph (" << P(MpsToKmh(c->speed_mps))
          << " km/h, " << P(c->speed_mps) << " m/s), hunting at " << P(c->freq_hz)
          << " Hz (bracket " << P(c->bracket_mps) << " m/s, " << c->iterations << " bisections)\n";
    } else {
      out << "critical speed: stable up to " << P(MpsToMph(c->v_max_mps)) << " mph ("
          << P(MpsToKmh(c->v_max_mps)) << " km/h), the end of the scan\n";
    }
  }
  return out.str();
}

Json VehicleSummaryJson(const Vehicle& v, const LinearSystem& s) {
  Json j;
  j["name"] = v.name;
  j["plane"] = std::string(kPlaneNames.Name(v.plane));
  j["input_quantity"] = v.input_quantity;
  j["description"] = v.description;
  j["source"] = v.source;
  j["dofs"] = s.n();
  j["inputs"] = s.p();
  Json outs = Json::array();
  for (const auto& o : s.outputs) outs.push_back(o.name);
  j["outputs"] = outs;
  j["speed_dependent"] = s.SpeedDependent();
  j["flange_contact"] = !s.flanges.empty();
  return j;
}

// ---------------------------------------------------------------------------------------------
namespace {

constexpr double kThesisRangeHz = 20.0;

int ModesInRange(const ModesResult& m) {
  int n = 0;
  for (const Mode& md : m.modes) n += (md.oscillatory ? md.damped_hz : md.undamped_hz) <= kThesisRangeHz ? 1 : 0;
  return n;
}

const Mode* ModeOf(const ModesResult& m, const LinearSystem& s, const std::string& dof) {
  int d = -1;
  for (int i = 0; i < s.n(); ++i) if (s.dofs[i].name == dof) d = i;
  if (d < 0) return nullptr;
  // Only modes in the thesis's analysis range, 0 to 20 Hz (TF.F77, §2.6.1), are candidates.
  const Mode* best = nullptr;
  for (const Mode& md : m.modes) {
    if ((md.oscillatory ? md.damped_hz : md.undamped_hz) > kThesisRangeHz) continue;
    if (best == nullptr || md.shares[d] > best->shares[d]) best = &md;
  }
  return best;
}

struct TableRow {
  std::string table, vehicle, label, thesis, damped, undamped, zeta, diff, note;
};

std::string ModeList(const LinearSystem& s, const ModesResult& m) {
  std::ostringstream out;
  out << "| damped [Hz] | undamped [Hz] | damping ratio | dominant DOF | its share |\n|---|---|---|---|---|\n";
  for (const Mode& md : m.modes) {
    out << "| " << (md.oscillatory ? Fixed(md.damped_hz, 2) : "overdamped") << " | " << Fixed(md.undamped_hz, 2)
        << " | " << Fixed(md.damping_ratio, 3) << " | " << md.dominant_dof << " | " << Fixed(md.dominant_share, 2) << " |\n";
  }
  (void)s;
  return out.str();
}

int ResonanceRows(const Vehicle& v, std::vector<TableRow>& rows, double* sq_err = nullptr,
                  std::string* mode_list = nullptr) {
  const LinearSystem s = Assemble(v);
  const ModesResult m = ComputeModes(s);
  if (mode_list) *mode_list = ModeList(s, m);
  for (const ThesisResonance& t : v.thesis_resonances) {
    TableRow r;
    r.table = t.table;
    r.vehicle = v.name;
    r.label = t.label;
    r.thesis = t.freq_hz ? FormatDouble(*t.freq_hz) : "-";
    const Mode* md = ModeOf(m, s, t.dof);
    if (md == nullptr) {
      r.damped = "no such DOF";
    } else {
      r.damped = md->oscillatory ? Fixed(md->damped_hz, 2) : "overdamped";
      r.undamped = Fixed(md->undamped_hz, 2);
      r.zeta = Fixed(md->damping_ratio, 3);
      if (t.freq_hz && md->oscillatory) {
        const double d = (md->damped_hz - *t.freq_hz) / *t.freq_hz;
        r.diff = Fixed(100 * d, 1) + " %";
        if (sq_err) *sq_err += d * d;
      }
    }
    r.note = t.note;
    rows.push_back(r);
  }
  return ModesInRange(m);
}

// The thesis's frequencies and the model's modes below 20 Hz, both in ascending order, paired
// one to one (only the lowest modes if the model has more). Returns the rms relative difference.
double OrderedMatch(const Vehicle& v, std::ostringstream& out) {
  const LinearSystem s = Assemble(v);
  const ModesResult m = ComputeModes(s);
  std::vector<std::pair<double, std::string>> thesis;
  for (const auto& t : v.thesis_resonances) if (t.freq_hz) thesis.push_back({*t.freq_hz, t.label});
  std::sort(thesis.begin(), thesis.end());
  std::vector<const Mode*> modes;
  for (const Mode& md : m.modes) if (md.oscillatory && md.damped_hz <= kThesisRangeHz) modes.push_back(&md);
  std::sort(modes.begin(), modes.end(), [](const Mode* a, const Mode* b) { return a->damped_hz < b->damped_hz; });
  out << "| thesis resonance | thesis [Hz] | computed damped [Hz] | dominant DOF | difference |\n|---|---|---|---|---|\n";
  double err = 0;
  const std::size_t n = std::min(thesis.size(), modes.size());
  for (std::size_t i = 0; i < n; ++i) {
    const double d = (modes[i]->damped_hz - thesis[i].first) / thesis[i].first;
    err += d * d;
    out << "| " << thesis[i].second << " | " << FormatDouble(thesis[i].first) << " | " << Fixed(modes[i]->damped_hz, 2)
        << " | " << modes[i]->dominant_dof << " | " << Fixed(100 * d, 1) << " % |\n";
  }
  for (std::size_t i = n; i < modes.size(); ++i) {
    out << "| (none in the table) | - | " << Fixed(modes[i]->damped_hz, 2) << " | " << modes[i]->dominant_dof << " | |\n";
  }
  return n > 0 ? std::sqrt(err / static_cast<double>(n)) : std::nan("");
}

std::string RenderRows(const std::vector<TableRow>& rows) {
  std::ostringstream out;
  out << "| table | vehicle | resonance | thesis [Hz] | computed damped [Hz] | undamped [Hz] | damping ratio | difference | reason where they differ |\n";
  out << "|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : rows) {
    out << "| " << r.table << " | " << r.vehicle << " | " << r.label << " | " << r.thesis << " | " << r.damped
        << " | " << r.undamped << " | " << r.zeta << " | " << r.diff << " | " << r.note << " |\n";
  }
  return out.str();
}

// ---- docs/validation.md, a section (or a comparison) at a time ----

void Introduction(std::ostream& out) {
  out << "# Validation of the vehicle models against the thesis\n\n"
         "GENERATED by `trackride modes --validation` (scripts/validation.sh); do not edit by hand.\n"
         "Frequencies in Hz. \"Computed damped\" is Im(lambda)/2pi of the mode dominated (largest\n"
         "kinetic-energy share) by the DOF the thesis names; the thesis's resonant frequencies are\n"
         "the imaginary parts of the eigenvalues (§6.2.4), so they are compared with the damped value.\n"
         "The models are assembled from the catalogue files (vehicle_response/catalogue) and are\n"
         "not tuned to the tables. Where a difference exceeds 5 % the last column gives the reason\n"
         "(or says that none was found).\n\n";
}

// Tables 6.1, 7.1, 8.1 and 8.2: each thesis resonance beside the mode its DOF dominates, then
// every mode of each vehicle.
void ResonanceTables(std::ostream& out) {
  out << "## Resonance tables 6.1, 7.1, 8.1, 8.2\n\n";
  std::vector<TableRow> rows;
  std::ostringstream lists;
  for (const char* name : {"two_axle_car", "two_axle_locomotive", "gondola_car", "unit_train"}) {
    std::string list;
    const int in_range = ResonanceRows(LoadVehicle(name), rows, nullptr, &list);
    lists << "### " << name << ": all modes (" << in_range << " below 20 Hz)\n\n" << list << '\n';
  }
  out << RenderRows(rows) << '\n'
      << "A thesis resonance is matched to the mode, among those below 20 Hz (the range of TF.F77, §2.6.1),\n"
         "in which the named DOF has the largest kinetic-energy share. The unit train's rows are not meaningful\n"
         "that way (its pivots are rigid): see the next section, which pairs them in order of frequency.\n"
         "The gondola car's leading bogie bounce (-5.8 %) has no reason found: the bogie's bounce is shared\n"
         "with the trailing bogie's (7.8 and 8.7 Hz, the shares 0.45 and 0.50 show the coupling through the\n"
         "car-body); the thesis's 8.3 Hz lies between the two.\n\n"
      << lists.str();
}

// The unit train with pivot stiffness `k2`, its modes paired with Table 7.1 in order of frequency.
void UnitTrainWithPivotStiffness(double k2, std::ostream& out) {
  Vehicle v = LoadVehicle("unit_train");
  for (Element& e : v.elements) {
    if (e.name.find("pivot") != std::string::npos) e.stiffness = k2;
  }
  std::ostringstream t;
  const double rms = OrderedMatch(v, t);
  std::vector<TableRow> r2;
  std::string list;
  const int in_range = ResonanceRows(v, r2, nullptr, &list);
  out << "### k2 = " << Sci(k2) << " N/m: " << in_range
      << " modes below 20 Hz (Table 7.1 lists 4)\n\n"
      << t.str() << "\nrms relative difference of the pairs: " << Fixed(100 * rms, 1) << " %\n\n"
      << list << '\n';
}

// Erratum 11: k2 of the unit train, eq 7.1's against the PARAMV listing's, and the one kept.
void UnitTrainPivotStiffness(std::ostream& out) {
  out << "## Unit train pivot stiffness k2 (erratum 11)\n\n"
         "Eq 7.1 prints k2 = 5e8 N/m, the PARAMV listing 4e6 N/m. With k2 = 5e8 the pivots are rigid: the cab,\n"
         "car-body, bogie and next car-body end move as one articulated assembly below 20 Hz, so the\n"
         "thesis's labels (cab, bogie) name where a mode is seen, not a DOF that dominates it, and matching\n"
         "by DOF share (table above) pairs them with the wrong modes. The table is therefore also compared\n"
         "in order of frequency: the thesis's four values against the model's modes below 20 Hz.\n\n";
  for (double k2 : {5e8, 4e6}) UnitTrainWithPivotStiffness(k2, out);
  out << "Decision: the catalogue keeps k2 = 5e8 N/m, the chapter's value. It gives exactly the four modes\n"
         "of Table 7.1 in the analysis range (its pivot modes are above 160 Hz), paired in order within\n"
         "+1, +5, +3 and -10 %. The listing's 4e6 N/m places the four lowest modes closer still, but adds a\n"
         "fifth, the cab bouncing on its own springs at 15.3 Hz, that Table 7.1 does not list although the\n"
         "thesis does list local bogie modes of 8-12 Hz for the gondola car (Table 6.1); and the listing's\n"
         "other values are misread throughout (erratum 10: its M3 = 350 kg and I3 = 700 kg m^2 against 2610\n"
         "and 7000 in eq 7.1). The -10 % of the highest mode (thesis 'bogie pitch' 5.3 Hz, model 4.75 Hz,\n"
         "dominated by the cab's pitch) is not explained: no parameter of eq 7.1 was changed to reach it.\n\n";
}

// Largest |H - 1| of a lateral output (|H| of a rotation) at s = 0 exactly: K q = D 1 for a
// unit shift of every input.
double WorstStaticGainError(const LinearSystem& s) {
  double worst = 0;
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(s.p());
  const Eigen::VectorXd q = s.K.fullPivLu().solve(s.D * ones);
  for (const OutputRow& o : s.outputs) {
    worst = std::max(worst, std::abs(o.q.dot(q) + o.u.dot(ones) - (o.unit == "m" ? 1.0 : 0.0)));
  }
  return worst;
}

// The wavelength of a rigid two-axle truck's kinematic oscillation (Klingel) [m], from the
// first wheelset: 2 pi sqrt((r0 a/lambda0)(1 + b^2/a^2)).
double KlingelWavelength_m(const Vehicle& v) {
  const double lam = v.wheelsets[0].conicity, r0 = v.wheelsets[0].rolling_radius_m,
               a = v.wheelsets[0].semi_gauge_m, b = v.wheelsets[0].x_m;
  return 2 * kPi * std::sqrt(r0 * a / lam * (1 + b * b / (a * a)));
}

// The lowest oscillatory mode (sway-yaw) of `base` with its creep coefficients scaled, against
// Klingel's frequency V / wavelength, at 7, 15 and 25 mph.
void SwayYawAgainstKlingel(const Vehicle& base, double wavelength, std::ostream& out) {
  out << "| creep factor | speed [mph] | sway-yaw mode, damped [Hz] | damping ratio | Klingel [Hz] | difference |\n"
         "|---|---|---|---|---|---|\n";
  for (double mph : {7.0, 15.0, 25.0}) {
    for (double factor : {1.0, 10.0, 100.0, 1000.0}) {
      Vehicle x = base;
      for (Wheelset& w : x.wheelsets) {
        w.f11_n *= factor;
        w.f22_n *= factor;
      }
      const double v = MphToMps(mph);
      const ModesResult mm = ComputeModes(Assemble(x), v);
      const Mode* sway = nullptr;
      for (const Mode& md : mm.modes) {
        if (md.oscillatory && (sway == nullptr || md.damped_hz < sway->damped_hz)) sway = &md;
      }
      const double klingel = v / wavelength;
      out << "| " << FormatDouble(factor) << " | " << FormatDouble(mph) << " | "
          << (sway ? Fixed(sway->damped_hz, 3) : "-") << " | "
          << (sway ? Fixed(sway->damping_ratio, 3) : "-") << " | " << Fixed(klingel, 3) << " | "
          << (sway ? Fixed(100 * (sway->damped_hz - klingel) / klingel, 2) + " %" : "-") << " |\n";
    }
  }
}

// The cab model's critical speed, by the scan of `trackride modes`.
void CabCriticalSpeed(const LinearSystem& s, std::ostream& out) {
  const CriticalSpeedResult c = CriticalSpeed(s);
  out << "\nWith eq 7.5's creep the mode is the kinematic one within a few per cent, lightly damped: the\n"
         "\"sharp peak at a very low frequency\" of §7.5.4, which the thesis attributes to the stiff primary\n"
         "suspension inhibiting steering. The thesis gives no number to compare it with.\n\n"
         "Its damping falls with speed. Critical speed from the eigenvalues (`trackride modes unit_train_cab_lateral\n"
         "--speed-mph 7 --critical-speed`): "
      << (c.found ? Fixed(MpsToMph(c.speed_mps), 2) + " mph (" + Fixed(c.speed_mps, 3) +
                        " m/s), hunting at " + Fixed(c.freq_hz, 2) + " Hz"
                  : "none below " + FormatDouble(kCriticalSpeedScanTop_mph) + " mph")
      << ".\nThe thesis does not discuss it. It depends on parts the reconstruction had to decide (the\n"
         "secondary spring's terms of erratum 23 and the car-body's reference of erratum 24) and the model has no\n"
         "flange contact, which §7.5.4 says guides the real train; treat it as the linear model's limit, not the\n"
         "train's.\n\n";
}

// The unit train's lateral cab model: no thesis frequency, so physics checks (docs/vehicles.md):
// its static gain, its modes, its sway-yaw mode against Klingel's and its critical speed.
void UnitTrainLateralCab(std::ostream& out) {
  const Vehicle base = LoadVehicle("unit_train_cab_lateral");
  const double wavelength = KlingelWavelength_m(base);
  const LinearSystem s = Assemble(base);
  out << "## Unit train lateral cab model (§7.5, eq 7.2-7.5)\n\n"
         "The thesis states no resonance for this model (no table; §7.5.4 speaks of a \"sharp peak at a very\n"
         "low frequency\" and of drop-outs at f = NV/4b, eq 7.11; Figs 7.13-7.16 are missing). The model is the\n"
         "reconstruction of docs/vehicles.md (errata 19, 22-25), with the car-body's centre on the track under it\n"
         "(erratum 24). What it is checked against is physics.\n\n"
         "Static gain (s = 0, K q = D 1): largest |H - 1| of a lateral output (|H| of a rotation) for a uniform shift\n"
         "of the track "
      << Below(WorstStaticGainError(s), 1e-12) << ".\n\n"
      << "Modes at 7 mph (3.13 m/s, the Bevercotes tests of §7.3.1):\n\n"
      << ModeList(s, ComputeModes(s, MphToMps(7))) << '\n'
      << "The sway-yaw mode against the kinematic oscillation of a rigid two-axle truck (Klingel):\n"
         "wavelength 2 pi sqrt((r0 a/lambda0)(1 + b^2/a^2)) = "
      << Fixed(wavelength, 3) << " m, i.e. f = V/" << Fixed(wavelength, 3)
      << "; creep coefficients scaled from eq 7.5.\n\n";
  SwayYawAgainstKlingel(base, wavelength, out);
  CabCriticalSpeed(s, out);
}

// Eq 2.28 with errata 1 and 2: the two-axle car's front-of-vehicle response, assembled, against
// z + x theta in closed form.
void TwoAxleCarClosedForm(std::ostream& out) {
  const LinearSystem s = Assemble(LoadVehicle("two_axle_car"));
  const double m = 1134, i = 1100, k = 2e6, c = 1.5e4, b = 0.69, x = 1.675;
  const double v = MphToMps(15);
  double worst = 0;
  FrequencyGridOptions g;
  const ResponseCache cache(s, g.Frequencies());
  const Eigen::MatrixXcd h = cache.Outputs(v);
  for (std::size_t n = 0; n < g.Frequencies().size(); ++n) {
    const double w = 2 * kPi * g.Frequencies()[n];
    const Complex jw(0, w);
    const Complex t2 = std::exp(-jw * (2 * b / v));
    const Complex z = (c * jw + k) * (1.0 + t2) / (-m * w * w + 2.0 * c * jw + 2.0 * k);
    const Complex th =
        b * (c * jw + k) * (1.0 - t2) / (-i * w * w + 2 * b * b * c * jw + 2 * b * b * k);
    worst =
        std::max(worst, std::abs(h(0, static_cast<long>(n)) - (z + x * th)) / std::abs(z + x * th));
  }
  out << "## Two-axle car against its closed form (eq 2.28 with errata 1 and 2)\n\n"
         "Front of vehicle (1.675 m ahead), 15 mph (24.14 km/h), 0.1 to 20 Hz in 0.1 Hz steps: largest relative\n"
         "difference between the assembled model and z + x theta from eq 2.28 "
      << Below(worst, 1e-12) << ".\n\n";
}

// Eq 4.2: a suspensionless vehicle's band rms is the track's own acceleration in the band.
void SuspensionlessVehicle(std::ostream& out) {
  const Vehicle v = LoadVehicle("suspensionless_vehicle");
  const LinearSystem s = Assemble(v);
  RespondOptions o;
  o.speed_mps = MphToMps(15);
  const InputSpectrum in = InputSpectrum::PowerLaw("vertical_profile", 5e-8, 4);
  const RespondResult r = Respond(v, s, in, o);
  double worst = 0;
  for (std::size_t b = 0; b < r.rms.bands.size(); ++b) {
    const Band& band = r.rms.bands[b];
    const double expect = std::sqrt(std::pow(2 * kPi, 4) * 5e-8 * std::pow(o.speed_mps, 3) *
                                    (band.upper_hz - band.lower_hz));
    worst = std::max(worst, std::abs(r.rms.outputs[0].rms[b] - expect) / expect);
  }
  out << "## Suspensionless vehicle (eq 4.2)\n\n"
         "A = 5e-8 m^2 (cyc/m)^3, n = 4, 15 mph: band rms against sqrt((2 pi)^4 A V^3 df), bands 1 to 20 Hz:\n"
         "largest relative difference "
      << Sci(worst) << ".\n\n";
}

// Fig 5.5: the pair of independently rotating wheels with flange contact (the describing
// function) against its tread-only response.
void PairOfWheelsFlangeContact(std::ostream& out) {
  const Vehicle v = LoadVehicle("pair_of_wheels");
  const LinearSystem s = Assemble(v);
  const double speed = MphToMps(17.5);
  const InputSpectrum in = InputSpectrum::PowerLaw("lateral_alignment", 5e-6, 2);  // eq 5.28
  const std::vector<double> f{0.5, 1, 2, 3, 4, 5, 6, 8, 10, 15, 20};
  const FlangeResponse fr = SolveFlangeContact(s, f, speed, in);
  const ResponseCache lin(s, f, speed);
  const Eigen::MatrixXcd hl = lin.Outputs(speed);
  out << "Fig 5.5: pair of independently rotating wheels, 17.5 mph (28.16 km/h), S_a = 5e-6/Omega^2 (eq 5.28).\n"
         "|h| is the sway per unit alignment; B the solved amplitude of rail minus wheel (eq 5.27),\n"
         "delta = 4.5 mm.\n\n"
         "| f [Hz] | B_a [mm] | B [mm] | contact | N(B) [N/m] | abs h, linear (tread) | abs h, describing function | ratio | residual [m] | iterations |\n"
         "|---|---|---|---|---|---|---|---|---|---|\n";
  for (std::size_t k = 0; k < f.size(); ++k) {
    const auto& p = fr.points[k];
    const double a = std::abs(hl(0, static_cast<long>(k))),
                 d = std::abs(fr.outputs(0, static_cast<long>(k)));
    out << "| " << FormatDouble(f[k]) << " | " << Fixed(1e3 * p.input_amplitude_m, 2) << " | "
        << Fixed(1e3 * p.amplitude_m, 2) << " | " << (p.contact ? "yes" : "no") << " | "
        << Sci(p.stiffness_n_per_m) << " | " << Fixed(a, 4) << " | " << Fixed(d, 4) << " | "
        << Fixed(d / a, 3) << " | " << Below(p.residual_m, 1e-12) << " | " << p.iterations
        << " |\n";
  }
  out << "\nWithout contact the describing function is the tread's stiffness and the equation for B is\n"
         "linear: B is then solved exactly, with no iteration (0 in the last column).\n"
         "The thesis: the solutions differ below about 4 Hz (flange contact) and are identical above.\n\n";
}

// One row of Fig 5.13's table: wheelset `w` with its creep coefficients times `factor` and its
// suspension stiffnesses times `soft`.
void WheelsetCriticalSpeedRow(const Vehicle& w, double factor, double soft, std::ostream& out) {
  Vehicle x = w;
  x.wheelsets[0].f11_n *= factor;
  x.wheelsets[0].f22_n *= factor;
  for (Element& e : x.elements) e.stiffness *= soft;
  CriticalSpeedOptions co;
  co.v_max_mps = 300;
  const CriticalSpeedResult c = CriticalSpeed(Assemble(x), co);
  out << "| " << FormatDouble(factor) << " | " << (soft == 1.0 ? "eq 5.29" : "10 x more flexible")
      << " | " << (c.found ? Fixed(c.speed_mps, 2) : "> " + Fixed(co.v_max_mps, 0)) << " | "
      << (c.found ? Fixed(MpsToMph(c.speed_mps), 1) : "-") << " | "
      << (c.found ? Fixed(MpsToKmh(c.speed_mps), 1) : "-") << " | "
      << (c.found ? Fixed(c.freq_hz, 2) : "-") << " |\n";
}

// Fig 5.13: the conventional wheelset's critical speed from the eigenvalues against the
// classical large-creep limit and eq 5.48 (erratum 13).
void WheelsetCriticalSpeeds(std::ostream& out) {
  Vehicle w = LoadVehicle("wheelset");
  w.wheelsets[0].conicity = 0.5;  // Fig 5.13
  w.wheelsets[0].kg_flange_n_per_m = 0;
  w.wheelsets[0].flange_clearance_m = 0;
  // Eq 5.29's values, ky being K_y + K_gt.
  const double m = 150, izz = 35, ky = 2e6 + 32500, kpsi = 6e4, a = 0.38, r0 = 0.178, lam = 0.5;
  const double classical = std::sqrt((r0 * a / lam) * (ky + kpsi / (a * a)) / (m + izz / (a * a)));
  const double eq548 = std::sqrt((r0 * a / lam) * ky / m);
  out << "Fig 5.13: conventional wheelset, conicity 0.5, eq 5.29 values; critical speed from the eigenvalues\n"
         "(lowest speed where a real part turns positive) for creep coefficients scaled from eq 5.19, and the\n"
         "classical large-creep limit V_c^2 = (r0 a/lambda0)(K_y + K_psi/a^2)/(m + I_zz/a^2) (K_y with the tread\n"
         "gravitational stiffness K_gt = 5 W) = "
      << Fixed(classical, 2) << " m/s (" << Fixed(MpsToMph(classical), 1)
      << " mph), eq 5.48 = " << Fixed(eq548, 2) << " m/s (" << Fixed(MpsToMph(eq548), 1)
      << " mph).\n\n"
         "| creep factor | suspension | critical speed [m/s] | [mph] | [km/h] | hunting frequency [Hz] |\n|---|---|---|---|---|---|\n";
  for (double factor : {1.0, 10.0, 100.0, 1000.0}) {
    for (double soft : {1.0, 0.1}) WheelsetCriticalSpeedRow(w, factor, soft, out);
  }
  out << "\nThe operating range of the gondola car is up to 25 mph (11.2 m/s, §6.1). With the eq 5.29\n"
         "suspension the critical speed is above it, as Fig 5.13 shows. With a ten times more flexible\n"
         "suspension (K_y and K_psi divided by 10) the eigenvalues give 9.7 m/s (21.7 mph), below it: the thesis's\n"
         "statement that the critical speed stays above the operating range is not reproduced. The eigenvalues\n"
         "agree with the classical limit for the flexible suspension too (0.1 m/s at creep factor 1000), so this is\n"
         "what eq 5.38-5.39 give with these values. Eq 5.48 (I_zz = K_psi = 0) overestimates the limit\n"
         "(erratum 13). Creep from eq 5.19 is already large: factor 1 is within 5 % of the limit.\n";
}

}  // namespace

std::string ValidationMarkdown() {
  std::ostringstream out;
  Introduction(out);
  ResonanceTables(out);
  UnitTrainPivotStiffness(out);
  UnitTrainLateralCab(out);
  TwoAxleCarClosedForm(out);
  SuspensionlessVehicle(out);
  out << "## Single wheelset (chapter 5)\n\n";
  PairOfWheelsFlangeContact(out);
  WheelsetCriticalSpeeds(out);
  return out.str();
}

}  // namespace trackride::vehicle_response
