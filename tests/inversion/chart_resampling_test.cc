// A digitised chart through the whole chain (synth -> ingest -> psd -> invert -> fit, the
// built executable): ingest's linear resampling attenuates the top of the band, and invert's
// compensation (docs/spectral.md, "Chart resampling") removes that bias from the fitted A.
// Each seed's track is also logged directly on the grid (the same realisation: the synth
// seed fixes the track, the format only how it is written), so each chart fit is compared
// with the fit of the same track without interpolation, a paired ratio whose spread is small.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace trackride {
namespace {

namespace fs = std::filesystem;

// The Ellington cross-level chart of samples/ (92 m, points 0.18 m apart with 50 % jitter, a
// 0.36 m grid) without reading noise, and the same track logged at the grid step.
const char* const kSurveyToml =
    "[survey]\ncolliery = \"Test\"\nroad = \"Chart bias\"\ndate = 1983-10-04\ngauge_m = 0.762\n\n"
    "[[channel]]\nname = \"cross-level\"\nquantity = \"cross_level\"\ninstrument = \"tilt\"\na = 3e-8\nn = 2\n"
    "length_m = 92.16\nhalf_base_m = 1.25\nx_units = \"m\"\ny_units = \"deg\"\n";
const char* const kChart =
    "format = \"chart\"\npoint_spacing_m = 0.18\njitter = 0.5\ngrid_spacing_m = 0.36\nreading_noise = 0\n";
const char* const kLogged = "format = \"logged\"\nsample_step = 0.36\nreading_noise = 0\n";

void Trackride(const std::string& args) {
  const std::string cmd = std::string(TRACKRIDE_BINARY) + " " + args + " > /dev/null";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << cmd;
}

double FittedA(const fs::path& fits, const std::string& quantity) {
  std::ifstream in(fits / "fits.json");
  const nlohmann::json j = nlohmann::json::parse(in);  // kept: a range-for over a temporary's member dangles
  for (const nlohmann::json& f : j.at("fits")) {
    if (f.at("quantity").get<std::string>() == quantity) return f.at("A").get<double>();
  }
  ADD_FAILURE() << "no " << quantity << " fit in " << fits;
  return 1;
}

// synth SPEC --seed SEED, then ingest, psd and invert with their defaults, into dir/{s,i,p,v}.
void RunToInvert(const fs::path& spec, const fs::path& dir, int seed) {
  Trackride("synth " + spec.string() + " --out " + (dir / "s").string() + " --seed " + std::to_string(seed));
  Trackride("ingest " + (dir / "s").string() + " --out " + (dir / "i").string() + " 2>/dev/null");
  Trackride("psd " + (dir / "i").string() + " --out " + (dir / "p").string());
  Trackride("invert " + (dir / "p").string() + " --out " + (dir / "v").string() +
            " --csv");  // read below
}

// What the resampling gain that ingest recorded predicts for the uncompensated fit: the fixed-n
// estimate of A is the nu-weighted mean of S Omega^n over the fitted bins, so dividing the
// spectrum by G scales it by the nu-weighted mean of G over them (column resampling_gain of
// the compensated spectrum; the fitted bins are those with a density).
double PredictedUncompensatedRatio(const fs::path& inverted) {
  std::ifstream in(inverted / "cross-level.psd.csv");
  std::string line, header;
  std::vector<std::string> names;
  double num = 0, den = 0;
  int density = -1, dof = -1, gain = -1;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> f;
    std::size_t start = 0;
    for (std::size_t e; (e = line.find(',', start)) != std::string::npos; start = e + 1) f.push_back(line.substr(start, e - start));
    f.push_back(line.substr(start));
    if (density < 0) {
      for (int i = 0; i < static_cast<int>(f.size()); ++i) {
        if (f[i] == "density") density = i;
        if (f[i] == "dof") dof = i;
        if (f[i] == "resampling_gain") gain = i;
      }
      if (density < 0 || dof < 0 || gain < 0) ADD_FAILURE() << "columns missing in " << inverted;
      continue;
    }
    if (f[density].empty()) continue;  // masked
    num += std::stod(f[dof]) * std::stod(f[gain]);
    den += std::stod(f[dof]);
  }
  return num / den;
}

struct MeanSe {
  double mean = 0, se = 0;
};
MeanSe Stats(const std::vector<double>& x) {
  MeanSe m;
  for (double v : x) m.mean += v / static_cast<double>(x.size());
  double ss = 0;
  for (double v : x) ss += (v - m.mean) * (v - m.mean);
  m.se = std::sqrt(ss / static_cast<double>(x.size() - 1) / static_cast<double>(x.size()));
  return m;
}

TEST(ChartResampling, CompensationRemovesTheInterpolationBiasFromTheFittedA) {
  const fs::path dir = fs::temp_directory_path() / ("trackride_chart_resampling_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "chart.toml") << kSurveyToml << kChart;
  std::ofstream(dir / "logged.toml") << kSurveyToml << kLogged;
  constexpr int kSeeds = 30;
  std::vector<double> compensated, uncompensated, explained;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    const fs::path d = dir / std::to_string(seed);
    for (const char* kind : {"chart", "logged"}) {
      const fs::path k = d / kind;
      RunToInvert(dir / (std::string(kind) + ".toml"), k, seed);
      // Noise-free: the resampling alone, without the reading-noise floor's own effect.
      Trackride("fit " + (k / "v").string() + " --no-lateral-estimate --noise-floor off --out " + (k / "f").string());
    }
    Trackride("invert " + (d / "chart/p").string() + " --no-resampling-compensation --out " + (d / "chart/v0").string());
    Trackride("fit " + (d / "chart/v0").string() + " --no-lateral-estimate --noise-floor off --out " +
              (d / "chart/f0").string());
    if (HasFatalFailure()) return;
    const double logged = FittedA(d / "logged/f", "cross_level");
    compensated.push_back(FittedA(d / "chart/f", "cross_level") / logged);
    uncompensated.push_back(FittedA(d / "chart/f0", "cross_level") / logged);
    explained.push_back(uncompensated.back() / PredictedUncompensatedRatio(d / "chart/v"));
  }
  // Seeded, so deterministic; the bounds are 4 standard errors of the paired mean, estimated
  // from the seeds themselves (for an unbiased estimator a chance failure, t with 29 dof, would
  // be about 4e-4).
  const MeanSe c = Stats(compensated), u = Stats(uncompensated), e = Stats(explained);
  std::printf("chart A / logged A over %d seeds: compensated %.4f +- %.4f, uncompensated %.4f +- %.4f, "
              "uncompensated / predicted %.4f +- %.4f\n",
              kSeeds, c.mean, c.se, u.mean, u.se, e.mean, e.se);
  EXPECT_NEAR(c.mean, 1.0, 4 * c.se) << "compensated chart A / logged A over " << kSeeds << " seeds";
  // The bias it removes is there (linear interpolation from points 0.18 m apart loses about
  // 14 % of A over the band to the 0.36 m grid's Nyquist frequency, docs/spectral.md) and is
  // what the recorded gain predicts.
  EXPECT_LT(u.mean, 1.0 - 4 * u.se) << "uncompensated";
  EXPECT_NEAR(e.mean, 1.0, 4 * e.se) << "uncompensated A / its prediction from the gain";
  EXPECT_LT(c.se, 0.01);
  fs::remove_all(dir);
}

// Charts with the samples' reading noise (0.002 deg on cross-level, 0.005 deg on the gradient,
// as samples/ellington-main-arterial): the noise is divided by |H|^2 G on the way to the
// track, and the fit's reading-noise floor (fit --noise-floor auto, the default for charts:
// used where significant at 1 %; docs/fit.md) takes it out again where it is found; a floor
// too weak to be found leaves A a little high (the safe side). Compared with the same tracks
// logged without noise.
const char* const kNoisySurvey =
    "[survey]\ncolliery = \"Test\"\nroad = \"Chart noise\"\ndate = 1983-10-04\ngauge_m = 0.762\n\n";
std::string NoisyChannel(const std::string& name, const std::string& quantity, const std::string& instrument,
                         const std::string& a, int n, const std::string& noise_deg, bool chart) {
  return "[[channel]]\nname = \"" + name + "\"\nquantity = \"" + quantity + "\"\ninstrument = \"" + instrument +
         "\"\na = " + a + "\nn = " + std::to_string(n) +
         "\nlength_m = 92.16\nhalf_base_m = 1.25\nx_units = \"m\"\ny_units = \"deg\"\n" +
         (chart ? "format = \"chart\"\npoint_spacing_m = 0.18\njitter = 0.5\ngrid_spacing_m = 0.36\n"
                  "x_resolution = 0.001\ny_resolution = 0.0001\nreading_noise = " + noise_deg + "\n"
                : std::string("format = \"logged\"\nsample_step = 0.36\nreading_noise = 0\n"));
}

TEST(ChartNoise, TheFitsNoiseFloorTakesTheChartsReadingNoiseOut) {
  const fs::path dir = fs::temp_directory_path() / ("trackride_chart_noise_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (bool chart : {true, false}) {
    std::ofstream(dir / (chart ? "chart.toml" : "logged.toml"))
        << kNoisySurvey << NoisyChannel("cross-level", "cross_level", "tilt", "3e-8", 2, "0.002", chart) << '\n'
        << NoisyChannel("gradient", "vertical_profile", "gradient", "5e-8", 4, "0.005", chart);
  }
  constexpr int kSeeds = 30;
  std::vector<double> xl_floor, xl_off, vp_floor, vp_off;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    const fs::path d = dir / std::to_string(seed);
    for (const char* kind : {"chart", "logged"}) RunToInvert(dir / (std::string(kind) + ".toml"), d / kind, seed);
    Trackride("fit " + (d / "logged/v").string() + " --no-lateral-estimate --noise-floor off --out " + (d / "lf").string());
    Trackride("fit " + (d / "chart/v").string() + " --no-lateral-estimate --out " + (d / "fa").string());
    Trackride("fit " + (d / "chart/v").string() + " --no-lateral-estimate --noise-floor off --out " + (d / "fo").string());
    if (HasFatalFailure()) return;
    xl_floor.push_back(FittedA(d / "fa", "cross_level") / FittedA(d / "lf", "cross_level"));
    xl_off.push_back(FittedA(d / "fo", "cross_level") / FittedA(d / "lf", "cross_level"));
    vp_floor.push_back(FittedA(d / "fa", "vertical_profile") / FittedA(d / "lf", "vertical_profile"));
    vp_off.push_back(FittedA(d / "fo", "vertical_profile") / FittedA(d / "lf", "vertical_profile"));
  }
  const MeanSe xf = Stats(xl_floor), xo = Stats(xl_off), vf = Stats(vp_floor), vo = Stats(vp_off);
  std::printf("noisy chart A / noise-free logged A over %d seeds: cross-level with floor %.4f +- %.4f, without "
              "%.4f +- %.4f; vertical profile with floor %.4f +- %.4f, without %.4f +- %.4f\n",
              kSeeds, xf.mean, xf.se, xo.mean, xo.se, vf.mean, vf.se, vo.mean, vo.se);
  // With the default (auto): the truth within 4 standard errors of the paired mean.
  EXPECT_NEAR(xf.mean, 1.0, 4 * xf.se);
  EXPECT_NEAR(vf.mean, 1.0, 4 * vf.se);
  // Without it the noise is counted as roughness: high by more than 4 standard errors.
  EXPECT_GT(xo.mean, 1.0 + 4 * xo.se);
  EXPECT_GT(vo.mean, 1.0 + 4 * vo.se);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace trackride
