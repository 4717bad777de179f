// report.html in a real browser: Debian's chromium, headless, loading the page alone in a
// folder with no network (every host name unresolvable, the page's own policy forbidding any
// fetch). It must log nothing to the console, draw every plot, keep a screenshot, and print on
// A4 with the speed table on the first page. The screenshot, the PDF and its first page are
// kept in TRACKRIDE_REPORTS_ARTEFACTS. Without chromium the tests are skipped and say so;
// scripts/install-deps.sh installs it, so CI runs them.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>

#include "core/artefact.h"
#include "reports/html.h"
#include "reports/html_report.h"
#include "tests/reports/processed_surveys.h"

namespace trackride::reports {
namespace {

namespace fs = std::filesystem;
using test::Shell;
using test::Slurp;
using test::Spit;
using ::testing::HasSubstr;

// TRACKRIDE_CHROMIUM, else chromium (or chromium-browser) on the PATH; "" if there is none.
std::string FindChromium() {
  if (const char* env = std::getenv("TRACKRIDE_CHROMIUM"); env != nullptr && *env != '\0')
    return env;
  for (const char* name : {"chromium", "chromium-browser"}) {
    const test::CommandRun r = Shell(std::string("command -v ") + name);
    if (r.code == 0 && !r.out.empty()) return r.out.substr(0, r.out.find('\n'));
  }
  return "";
}

std::string Quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// A folder holding only report.html (the html-road survey's), and a fresh browser profile per run.
class ReportInBrowser : public ::testing::Test {
 protected:
  void SetUp() override {
    chromium_ = FindChromium();
    if (chromium_.empty())
      GTEST_SKIP() << "chromium is not installed (scripts/install-deps.sh installs it)";
    dir_ = fs::temp_directory_path() / ("trackride_report_browser_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    page_ = HtmlReport(ProcessLayout(test::ProcessedSurveys() / "html-road"));
    Spit(dir_ / "report.html", page_);
    fs::create_directories(TRACKRIDE_REPORTS_ARTEFACTS);
  }
  void TearDown() override {
    if (!dir_.empty() && std::getenv("TRACKRIDE_KEEP_TEST_DIRS") == nullptr) fs::remove_all(dir_);
  }

  // Runs chromium on dir/page with `what` (--dump-dom, --screenshot=..., --print-to-pdf=...).
  test::CommandRun Chromium(const std::string& what, const std::string& page = "report.html") {
    static int run = 0;
    const fs::path profile = dir_ / ("profile-" + std::to_string(run++));
    const std::string cmd =
        "timeout 120 " + Quote(chromium_) +
        " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run "
        "--disable-background-networking"
        " --disable-component-update --disable-sync --user-data-dir=" +
        Quote(profile.string()) +
        " '--host-resolver-rules=MAP * ~NOTFOUND' --enable-logging=stderr --v=0 " + what + " " +
        Quote("file://" + (dir_ / page).string());
    return Shell(cmd + " 2>" + Quote((dir_ / "stderr.txt").string()) + " >" +
                 Quote((dir_ / "stdout.txt").string()) + "; echo $?");
  }
  std::string Stdout() const { return Slurp(dir_ / "stdout.txt"); }
  std::string Stderr() const { return Slurp(dir_ / "stderr.txt"); }

  // Loads an instrumented copy of the page: a script first in <head> records errors, failed
  // loads, policy violations and console messages; one last in <body> reads every canvas back
  // (painted pixels, the points its chart drew inside its plot area) and writes all of it as
  // JSON into the page, which --dump-dom prints.
  Json Inspect() {
    std::string page = page_;
    const std::string first = R"(<script>
window.testLog = [];
addEventListener('error', (e) => testLog.push('error: ' + (e.message || (e.target && e.target.outerHTML))), true);
addEventListener('unhandledrejection', (e) => testLog.push('rejection: ' + e.reason));
document.addEventListener('securitypolicyviolation', (e) => testLog.push('policy: ' + e.violatedDirective + ' ' + e.blockedURI));
for (const level of ['error', 'warn', 'log', 'info']) {
  const original = console[level];
  console[level] = function (...args) { testLog.push('console.' + level + ': ' + args.join(' ')); original.apply(console, args); };
}
</script>)";
    const std::string last = R"(<script>
(function () {
  const out = {log: testLog, resources: performance.getEntriesByType('resource').map((r) => r.name), plots: [],
               injected: typeof window.injected, injectedElements: document.querySelectorAll('.injected').length,
               heading: document.querySelector('h1').textContent, banner: document.getElementById('plot-status').hidden};
  for (const canvas of document.querySelectorAll('canvas')) {
    const pixels = canvas.getContext('2d').getImageData(0, 0, canvas.width, canvas.height).data;
    let painted = 0;
    for (let i = 3; i < pixels.length; i += 4) if (pixels[i] !== 0) painted++;
    const chart = Chart.getChart(canvas);
    let points = 0;
    if (chart) {
      const a = chart.chartArea;
      chart.data.datasets.forEach((d, i) => {
        for (const e of chart.getDatasetMeta(i).data) {
          if (isFinite(e.x) && isFinite(e.y) && e.x >= a.left - 1 && e.x <= a.right + 1 && e.y >= a.top - 1 && e.y <= a.bottom + 1) points++;
        }
      });
    }
    out.plots.push({id: canvas.dataset.chart, width: canvas.width, height: canvas.height, painted: painted,
                    chart: !!chart, points: points});
  }
  const pre = document.createElement('pre');
  pre.id = 'test-result';
  pre.textContent = JSON.stringify(out).replace(/[<>&]/g, (c) => '\\u' + c.charCodeAt(0).toString(16).padStart(4, '0'));
  document.body.appendChild(pre);
})();
</script>)";
    page.insert(page.find("<head>") + 6, first);
    page.insert(page.rfind("</body>"), last);
    Spit(dir_ / "inspect.html", page);
    const test::CommandRun r = Chromium("--virtual-time-budget=5000 --dump-dom", "inspect.html");
    const std::string dom = Stdout();
    const std::string open = "<pre id=\"test-result\">";
    const std::size_t at = dom.find(open);
    if (at == std::string::npos) {
      ADD_FAILURE() << "no result in the page; chromium said:\n" << r.out << Stderr();
      return Json::object();
    }
    return Json::parse(dom.substr(at + open.size(), dom.find("</pre>", at) - at - open.size()));
  }

  // The console messages chromium logged to stderr.
  std::vector<std::string> ConsoleLines() const {
    std::vector<std::string> lines;
    std::istringstream in(Stderr());
    for (std::string line; std::getline(in, line);) {
      if (line.find(":CONSOLE") != std::string::npos) lines.push_back(line);
    }
    return lines;
  }

  std::string chromium_;
  fs::path dir_;
  std::string page_;
};

TEST_F(ReportInBrowser, LoadsWithoutNetworkOrConsoleMessagesAndDrawsEveryPlot) {
  const Json r = Inspect();
  ASSERT_TRUE(r.contains("plots"));
  EXPECT_TRUE(r["log"].empty()) << r["log"].dump(1);
  EXPECT_TRUE(ConsoleLines().empty()) << ::testing::PrintToString(ConsoleLines());
  EXPECT_TRUE(r["resources"].empty())
      << r["resources"].dump(1);         // nothing fetched, not even a file beside it
  EXPECT_TRUE(r["banner"].get<bool>());  // the page's own "not every plot" banner is hidden
  // The plots the page's markup holds (before its data and scripts).
  const std::string markup = page_.substr(0, page_.find("id=\"report-data\""));
  std::size_t canvases = 0;
  for (std::size_t at = markup.find("<canvas "); at != std::string::npos;
       at = markup.find("<canvas ", at + 1))
    ++canvases;
  ASSERT_EQ(r["plots"].size(), canvases);
  EXPECT_GE(canvases, 11u);
  for (const Json& p : r["plots"]) {
    EXPECT_TRUE(p["chart"].get<bool>()) << p.dump();
    EXPECT_GT(p["points"].get<int>(), 0) << p.dump();
    EXPECT_GT(p["painted"].get<int>(), p["width"].get<int>() * p["height"].get<int>() / 100)
        << p.dump();
  }
}

TEST_F(ReportInBrowser, ARoadNameWithMarkupInItIsShownAsText) {
  const Json r = Inspect();
  ASSERT_TRUE(r.contains("heading"));
  EXPECT_EQ(r["heading"], std::string("Permissible speeds: Ellington, ") + test::kRoad);
  EXPECT_EQ(r["injected"], "undefined");
  EXPECT_EQ(r["injectedElements"], 0);
}

TEST_F(ReportInBrowser, AScreenshotIsKept) {
  const fs::path png = fs::path(TRACKRIDE_REPORTS_ARTEFACTS) / "report.png";
  fs::remove(png);
  const test::CommandRun r =
      Chromium("--window-size=900,2600 --hide-scrollbars --virtual-time-budget=5000 --screenshot=" +
               Quote(png.string()));
  ASSERT_TRUE(fs::exists(png)) << r.out << Stderr();
  const std::string bytes = Slurp(png);
  EXPECT_EQ(bytes.substr(1, 3), "PNG");
  EXPECT_GT(bytes.size(), 50000u);  // a page of tables and plots, not a blank one
  std::cout << "screenshot: " << png.string() << '\n';
}

TEST_F(ReportInBrowser, PrintsOnA4WithTheSpeedTableOnTheFirstPageAndASignOff) {
  const fs::path out = TRACKRIDE_REPORTS_ARTEFACTS;
  const fs::path pdf = out / "report.pdf";
  fs::remove(pdf);
  const test::CommandRun r = Chromium(
      "--no-pdf-header-footer --virtual-time-budget=5000 --print-to-pdf=" + Quote(pdf.string()));
  ASSERT_TRUE(fs::exists(pdf)) << r.out << Stderr();
  const test::CommandRun info = Shell("pdfinfo " + Quote(pdf.string()));
  ASSERT_EQ(info.code, 0) << "pdfinfo (poppler-utils) is needed: " << info.out;
  EXPECT_THAT(info.out, HasSubstr("(A4)"));
  const test::CommandRun first = Shell("pdftotext -layout -f 1 -l 1 " + Quote(pdf.string()) + " -");
  ASSERT_EQ(first.code, 0) << first.out;
  EXPECT_THAT(first.out, HasSubstr("3 Permissible speeds"));
  const Json speeds =
      ReadJsonFile(test::ProcessedSurveys() / "html-road" / "5-speeds" / "speeds.json");
  for (const Json& c : speeds["classes"]) {
    EXPECT_THAT(first.out, HasSubstr(c["class"]["name"].get<std::string>()));
    EXPECT_THAT(first.out, HasSubstr(Fixed(c["permissible"]["mph"].get<double>(), 2) + " mph"));
  }
  const test::CommandRun all = Shell("pdftotext " + Quote(pdf.string()) + " -");
  EXPECT_THAT(all.out, HasSubstr("Sign-off"));
  EXPECT_THAT(all.out, HasSubstr("Signature"));
  const test::CommandRun png =
      Shell("pdftoppm -f 1 -l 1 -r 80 -png -singlefile " + Quote(pdf.string()) + " " +
            Quote((out / "report-page-1").string()));
  EXPECT_EQ(png.code, 0) << png.out;
  EXPECT_TRUE(fs::exists(out / "report-page-1.png"));
}

}  // namespace
}  // namespace trackride::reports
