#include "tests/reports/processed_surveys.h"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>

namespace trackride::test {
namespace fs = std::filesystem;

namespace {

constexpr char kComplete[] = "complete";

void Run(const std::string& args) {
  const CommandRun r = Trackride(args);
  if (r.code != 0)
    throw std::runtime_error("trackride " + args + " exited " + std::to_string(r.code) + ":\n" +
                             r.out);
}

// The survey through the single commands, one folder each.
void Process(const fs::path& survey, const fs::path& dir) {
  const std::string d = dir.string();
  for (const std::string& step :
       {"ingest " + survey.string() + " --out " + d + "/1-ingest",
        "psd " + d + "/1-ingest --out " + d + "/2-psd",
        "invert " + d + "/2-psd --out " + d + "/3-invert",
        "fit " + d + "/3-invert --out " + d + "/4-fit",
        "speeds " + d + "/4-fit --ingest " + d + "/1-ingest --out " + d + "/5-speeds"}) {
    Run(step);
  }
}

// Escapes a TOML basic string.
std::string TomlString(const std::string& s) {
  std::string out = "\"";
  for (char c : s) out += c == '"' || c == '\\' ? std::string("\\") + c : std::string(1, c);
  return out + "\"";
}

void HtmlRoad(const fs::path& root) {
  const fs::path src = fs::path(TRACKRIDE_SOURCE_DIR) / "samples" / "ellington-main-arterial";
  const fs::path survey = root / "survey-html-road";
  fs::create_directories(survey);
  for (const char* f : {"cross-level.csv", "gradient.csv"}) fs::copy_file(src / f, survey / f);
  std::string toml = Slurp(src / "survey.toml");
  const std::string road = "road = \"Main arterial road\"";
  const std::size_t at = toml.find(road);
  if (at == std::string::npos)
    throw std::runtime_error("samples/ellington-main-arterial/survey.toml: no " + road);
  toml.replace(
      at, road.size(),
      "road = " + TomlString(kRoad) + "\nvehicles = [\"two_axle_car\", \"two_axle_locomotive\"]");
  Spit(survey / "survey.toml", toml);
  Run("process " + survey.string() + " --out " + (root / "html-road").string() + " --quiet");
}

// A seeded random walk of cross-level and profile (mm), and a 40 mm ramp of cross-level over
// 0.5 m at 220 m: 1.6 x the two-axle car's twist limit over its 1.38 m wheelbase.
void Twisted(const fs::path& root) {
  const fs::path survey = root / "survey-twisted";
  fs::create_directories(survey);
  std::ostringstream xl, vp;
  xl << "x,c\n";
  vp << "x,z\n";
  std::mt19937_64 random(20200101);
  double cross = 0, profile = 0;
  for (int i = 0; i <= 3000; ++i) {
    const double x = 0.1 * i;
    const double step =
        static_cast<double>(random() >> 11) * 0x1p-53 - 0.5;  // uniform in [-0.5, 0.5)
    cross = 0.98 * cross + 0.5 * step;
    profile = 0.995 * profile + 0.3 * step;
    const double ramp = std::clamp(80 * (x - 220), 0.0, 40.0);
    xl << x << "," << cross + ramp << "\n";
    vp << x << "," << profile << "\n";
  }
  Spit(survey / "xl.csv", xl.str());
  Spit(survey / "vp.csv", vp.str());
  Spit(survey / "survey.toml",
       "[survey]\ncolliery = \"Test colliery\"\nroad = \"Twisted road\"\ndate = "
       "2020-01-01\ngauge_m = 0.762\n"
       "vehicles = [\"two_axle_car\"]\n"
       "[[channel]]\nname = \"cross-level\"\nfile = \"xl.csv\"\nquantity = "
       "\"cross_level\"\ninstrument = \"direct\"\n"
       "format = \"logged\"\nx = { column = \"x\", units = \"m\" }\ny = { column = \"c\", units = "
       "\"mm\" }\n"
       "[[channel]]\nname = \"profile\"\nfile = \"vp.csv\"\nquantity = "
       "\"vertical_profile\"\ninstrument = \"direct\"\n"
       "format = \"logged\"\nx = { column = \"x\", units = \"m\" }\ny = { column = \"z\", units = "
       "\"mm\" }\n");
  Process(survey, root / "twisted");
}

}  // namespace

CommandRun Shell(const std::string& command) {
  static int calls = 0;
  const fs::path out =
      fs::temp_directory_path() /
      ("trackride_report_shell_" + std::to_string(::getpid()) + "_" + std::to_string(calls++));
  const int status = std::system((command + " >'" + out.string() + "' 2>&1").c_str());
  CommandRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = Slurp(out);
  fs::remove(out);
  return r;
}

void Spit(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + p.string());
}

void MakeProcessedSurveys(const fs::path& root) {
  fs::remove_all(root);
  fs::create_directories(root);
  HtmlRoad(root);
  Twisted(root);
  Spit(root / kComplete, "");
}

fs::path ProcessedSurveys() {
  const fs::path root = TRACKRIDE_REPORTS_FIXTURE;
  if (!fs::exists(root / kComplete)) MakeProcessedSurveys(root);
  return root;
}

}  // namespace trackride::test
