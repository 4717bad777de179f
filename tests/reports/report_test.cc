// report.html from processed surveys, as `trackride report` writes it: what the page holds and
// in which order, that text from the survey is escaped, that the same folders give the same
// bytes, and what it does with folders that do not belong together.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <regex>

#include "core/artefact.h"
#include "core/error.h"
#include "reports/html.h"
#include "reports/html_report.h"
#include "reports/report_page.h"
#include "tests/reports/processed_surveys.h"

namespace trackride::reports {
namespace {

namespace fs = std::filesystem;
using test::ProcessedSurveys;
using test::Slurp;
using ::testing::HasSubstr;
using ::testing::Not;

// A copy of a processed survey to spoil, removed at the end of the test.
class SpoiltCopy {
 public:
  explicit SpoiltCopy(const std::string& which)
      : dir_(fs::temp_directory_path() /
             ("trackride_report_" + which + "_" + std::to_string(::getpid()))) {
    fs::remove_all(dir_);
    fs::copy(ProcessedSurveys() / which, dir_, fs::copy_options::recursive);
  }
  ~SpoiltCopy() { fs::remove_all(dir_); }
  const fs::path& dir() const { return dir_; }

 private:
  fs::path dir_;
};

std::string Page(const std::string& which) {
  return HtmlReport(ProcessLayout(ProcessedSurveys() / which));
}

Json Speeds(const std::string& which) {
  return ReadJsonFile(ProcessedSurveys() / which / "5-speeds" / "speeds.json");
}

// The JSON of the page's plots.
Json PlotData(const std::string& page) {
  const std::string open = "<script type=\"application/json\" id=\"report-data\">";
  const std::size_t a = page.find(open) + open.size();
  return Json::parse(page.substr(a, page.find("</script>", a) - a));
}

TEST(ReportPage, LoadsNothingAndForbidsLoadingAnything) {
  const std::string page = Page("html-road");
  EXPECT_THAT(
      page, HasSubstr("<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'"));
  EXPECT_THAT(page, Not(HasSubstr("<link")));
  EXPECT_THAT(page, Not(HasSubstr("<img")));
  EXPECT_THAT(page, Not(HasSubstr("<iframe")));
  // Every script is inline: no element names a source.
  EXPECT_FALSE(std::regex_search(page, std::regex("<script[^>]*\\bsrc\\s*=", std::regex::icase)));
  EXPECT_FALSE(std::regex_search(
      page, std::regex("\\b(href|src)\\s*=\\s*[\"']?(https?:|//)", std::regex::icase)));
  EXPECT_THAT(page, HasSubstr("Chart.js v3"));  // the library, inlined
}

TEST(ReportPage, SameFoldersGiveTheSameBytesWhereverTheyAre) {
  const std::string page = Page("html-road");
  EXPECT_EQ(Page("html-road"), page);
  SpoiltCopy copy("html-road");  // elsewhere, nothing spoilt
  EXPECT_EQ(HtmlReport(ProcessLayout(copy.dir())), page);
  EXPECT_THAT(page, Not(HasSubstr(ProcessedSurveys().string())));
}

TEST(ReportPage, TextFromTheSurveyIsEscapedWhereverItLands) {
  const std::string page = Page("html-road");
  EXPECT_THAT(page, Not(HasSubstr("<script>window.injected")));
  EXPECT_THAT(page, Not(HasSubstr("<b class=\"injected\">")));
  EXPECT_THAT(
      page,
      HasSubstr(
          "<h1>Permissible speeds: Ellington, Main &lt;script&gt;window.injected = 1&lt;/script&gt;"
          "&lt;b class=&quot;injected&quot;&gt;arterial&lt;/b&gt; &amp; &#39;road&#39;</h1>"));
  EXPECT_THAT(page, HasSubstr("<title>Permissible speeds: Ellington, Main &lt;script&gt;"));
  // The printed footer's CSS string holds the road too, every markup character escaped.
  const std::size_t footer = page.find("@bottom-left { content: \"");
  ASSERT_NE(footer, std::string::npos);
  const std::string css = page.substr(footer, page.find("</style>", footer) - footer);
  EXPECT_THAT(css, HasSubstr("Main \\3c script\\3e window\\2e injected"));
}

TEST(ReportPage, SectionsComeInTheOrderAnEngineerReadsThem) {
  const std::string page = Page("html-road");
  std::size_t last = 0;
  for (const char* id :
       {"id=\"survey\"", "id=\"provenance\"", "id=\"speeds\"", "id=\"spectra\"", "id=\"ride\"",
        "id=\"amax\"", "id=\"kinematic\"", "id=\"warnings\"", "id=\"sign-off\"",
        "id=\"appendix-provenance\"", "id=\"appendix-criteria\""}) {
    const std::size_t at = page.find(id);
    ASSERT_NE(at, std::string::npos) << id;
    EXPECT_GT(at, last) << id;
    last = at;
  }
  for (const char* sign : {"Name</td>", "Signature</td>", "Date</td>"})
    EXPECT_THAT(page, HasSubstr(sign));
}

TEST(ReportPage, EveryClassHasItsSpeedWhatGovernsItAndItsFlags) {
  const std::string page = Page("html-road");
  const Json speeds = Speeds("html-road");
  ASSERT_EQ(speeds["classes"].size(), 2u);
  const std::size_t table = page.find("<table class=\"speeds\">");
  const std::string rows = page.substr(table, page.find("</table>", table) - table);
  for (const Json& c : speeds["classes"]) {
    const std::string name = c["class"]["name"];
    const std::size_t at = rows.find("<b>" + name + "</b>");
    ASSERT_NE(at, std::string::npos) << name;
    const std::string row = rows.substr(at, rows.find("</tr>", at) - at);
    ASSERT_TRUE(c["permissible"].is_object()) << name;
    EXPECT_THAT(row, HasSubstr(Fixed(c["permissible"]["mph"].get<double>(), 2) + " mph"));
    EXPECT_THAT(row, HasSubstr(Fixed(c["permissible"]["km_per_h"].get<double>(), 2) + " km/h"));
    EXPECT_THAT(row, HasSubstr(Esc(c["governing"].get<std::string>())));
    for (const Json& f : c["flags"])
      EXPECT_THAT(row, HasSubstr(">" + f.get<std::string>() + "</span>")) << name;
  }
  // The survey's provenance: the files ingest read, with their hashes.
  const Json index = ReadJsonFile(ProcessedSurveys() / "html-road" / "1-ingest" / "index.json");
  for (const Json& i : index["provenance"]["inputs"]) {
    EXPECT_THAT(page, HasSubstr(i["sha256"].get<std::string>()));
  }
}

TEST(ReportPage, DrawsEveryChannelsSpectraWithMaskedBinsTheLawItsBandAndTheReferences) {
  const std::string page = Page("html-road");
  const Json charts = PlotData(page)["charts"];
  // Per channel a measured and a track spectrum; the lateral estimate; per class a ride plot
  // and an A_max plot; per scanned record one along the chainage.
  EXPECT_EQ(charts.size(), 2u * 2 + 1 + 2 + 2 + 2);
  int tracks = 0;
  for (const auto& [id, c] : charts.items()) {
    EXPECT_THAT(page, HasSubstr("data-chart=\"" + id + "\"")) << id;
    std::string labels;
    for (const Json& s : c["series"]) labels += s["label"].get<std::string>() + "\n";
    if (labels.find("fitted law") == std::string::npos) continue;
    ++tracks;
    EXPECT_TRUE(c["x"]["log"].get<bool>());
    EXPECT_TRUE(c["y"]["log"].get<bool>());
    EXPECT_THAT(labels, HasSubstr("95 % interval of A"));
    EXPECT_THAT(labels, HasSubstr("masked bin"));
    EXPECT_FALSE(c["stripes"].empty());
    EXPECT_THAT(labels, HasSubstr("(thesis, n = "));
    EXPECT_THAT(labels, HasSubstr("British Rail"));
    EXPECT_THAT(labels, HasSubstr("Newly laid NCB"));
  }
  EXPECT_EQ(tracks, 2);  // the gradient's vertical profile has the FRA classes too
  EXPECT_THAT(page, HasSubstr("US FRA class 1 track, vertical profile"));
}

TEST(ReportPage, RideIsEveryBandsRmsAtThePermissibleSpeedAgainstThatBandsLimit) {
  const std::string page = Page("html-road");
  const Json charts = PlotData(page)["charts"];
  int drawn = 0;
  const Json speeds = Speeds("html-road");
  for (const Json& c : speeds["classes"]) {
    for (const Json& k : c["checks"]) {
      if (k["criterion"] != "ride") continue;
      const Json& bands = k["permissible"]["bands_at_limit"];
      ASSERT_GE(bands.size(), 10u);
      const std::string label = k["name"].get<std::string>() + " at " +
                                Fixed(k["permissible"]["speed"]["mph"].get<double>(), 2) + " mph";
      for (const auto& [id, chart] : charts.items()) {
        for (const Json& s : chart["series"]) {
          if (s["label"] != label) continue;
          ++drawn;
          ASSERT_EQ(s["data"].size(), bands.size());
          for (std::size_t i = 0; i < bands.size(); ++i) {
            EXPECT_EQ(s["data"][i][0].get<double>(),
                      PlotValue(bands[i]["nominal_hz"].get<double>()));
            EXPECT_EQ(s["data"][i][1].get<double>(), PlotValue(bands[i]["rms_mps2"].get<double>()));
          }
        }
        const std::string limit =
            "limit " + k["axis"].get<std::string>() + ", " + k["exposure"].get<std::string>();
        for (const Json& s : chart["series"]) {
          if (s["label"] == limit && chart["series"].dump().find(label) != std::string::npos) {
            EXPECT_EQ(s["data"][0][1].get<double>(),
                      PlotValue(bands[0]["limit_mps2"].get<double>()));
          }
        }
      }
    }
  }
  EXPECT_EQ(drawn, 3);  // the car's two passengers, the locomotive's driver
}

TEST(ReportPage, AClassOverItsTwistLimitHasNoSpeedAndTheReportSaysWhere) {
  const std::string page = Page("twisted");
  const Json car = Speeds("twisted")["classes"][0];
  ASSERT_TRUE(car["permissible"].is_null());
  EXPECT_THAT(page, HasSubstr("<td class=\"speed\">NO SPEED</td>"));
  EXPECT_THAT(page, HasSubstr(">KINEMATIC</span>"));
  const Json& e = car["kinematic"][0]["exceedances"][0];
  EXPECT_THAT(page, HasSubstr(Num(e["from_m"].get<double>(), 6) + "\u2013" +
                              Num(e["to_m"].get<double>(), 6) + " m"));
  // Along the chainage: the stretch over the limit as a stripe around the ramp at 220 m.
  bool stripe = false;
  const Json charts = PlotData(page)["charts"];
  for (const auto& [id, c] : charts.items()) {
    for (const Json& s : c.value("stripes", Json::array())) {
      stripe = stripe || (s["from"].get<double>() <= 220.5 && s["to"].get<double>() >= 219.5);
    }
  }
  EXPECT_TRUE(stripe);
}

TEST(ReportPage, AStageMadeFromOtherFilesThanThoseBesideItStopsTheSignOff) {
  SpoiltCopy copy("html-road");
  // invert run again with another option, and the stages after it not.
  const std::string d = copy.dir().string();
  const test::CommandRun r =
      test::Trackride("invert " + d + "/2-psd --out " + d + "/3-invert --water-level 0.2");
  ASSERT_EQ(r.code, 0) << r.out;
  const std::string page = HtmlReport(ProcessLayout(copy.dir()));
  EXPECT_THAT(page, HasSubstr("do not belong together"));
  EXPECT_THAT(page, HasSubstr("the fit stage was made from another invert/gradient.psd.json"));
  EXPECT_THAT(page, HasSubstr("Not to be signed"));
  EXPECT_THAT(Page("html-road"), Not(HasSubstr("Not to be signed")));
}

TEST(ReportPage, FoldersOfAnotherSurveyAreBadInput) {
  SpoiltCopy copy("html-road");
  fs::remove_all(copy.dir() / "5-speeds");
  fs::copy(ProcessedSurveys() / "twisted" / "5-speeds", copy.dir() / "5-speeds",
           fs::copy_options::recursive);
  try {
    HtmlReport(ProcessLayout(copy.dir()));
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().field, "survey");
    EXPECT_THAT(e.what(), HasSubstr("5-speeds"));
    EXPECT_THAT(e.what(), HasSubstr("Twisted road"));
  }
}

TEST(ReportPage, AHandEditedSpeedsArtefactIsBadInputNamingTheField) {
  SpoiltCopy copy("html-road");
  const fs::path file = copy.dir() / "5-speeds" / "speeds.json";
  const Json good = ReadJsonFile(file);
  const auto field_of = [&](const Json& speeds) {
    test::Spit(file, speeds.dump(1));
    try {
      HtmlReport(ProcessLayout(copy.dir()));
    } catch (const InputError& e) {
      return e.where().field;
    }
    return std::string("(no error)");
  };
  Json j = good;
  j.erase("warnings");
  EXPECT_EQ(field_of(j), "warnings");
  j = good;
  j["classes"][1]["checks"][0]["permissible"].erase("at_limit");
  EXPECT_EQ(field_of(j), "classes[1].checks[0].permissible.at_limit");
  j = good;
  j["classes"][0]["flags"] = "DOUBTFUL FIT";
  EXPECT_EQ(field_of(j), "classes[0].flags");
}

// speeds.json's form for a model with a growing mode at the first failing speed (hunting).
TEST(ReportPage, AModelThatHuntsAtTheFirstFailureIsSaidToWhereItsNumbersWouldBe) {
  SpoiltCopy copy("html-road");
  const fs::path file = copy.dir() / "5-speeds" / "speeds.json";
  Json j = ReadJsonFile(file);
  Json& check = j["classes"][0]["checks"][0];
  check["permissible"]["at_first_failure"] = {
      {"margin", nullptr},
      {"unstable", {{"growing_mode_hz", 2.25}, {"meaning", "a mode of the model grows"}}}};
  test::Spit(file, j.dump(1));
  const std::string page = HtmlReport(ProcessLayout(copy.dir()));
  EXPECT_THAT(page, HasSubstr("unstable: a mode at 2.25 Hz grows (hunting"));
}

TEST(ReportCommand, WritesDirReportHtmlAndExits2NamingAMissingFolder) {
  SpoiltCopy copy("twisted");
  const test::CommandRun ok = test::Trackride("report " + copy.dir().string());
  ASSERT_EQ(ok.code, 0) << ok.out;
  EXPECT_EQ(Slurp(copy.dir() / "report.html"), Page("twisted"));
  const test::CommandRun out = test::Trackride("report " + copy.dir().string() + " --out " +
                                               (copy.dir() / "x" / "r.html").string());
  ASSERT_EQ(out.code, 0) << out.out;
  EXPECT_TRUE(fs::exists(copy.dir() / "x" / "r.html"));

  const test::CommandRun inside = test::Trackride("report " + copy.dir().string() + " --out " +
                                                  (copy.dir() / "5-speeds" / "r.html").string());
  EXPECT_EQ(inside.code, 2) << inside.out;
  EXPECT_THAT(inside.out, HasSubstr("--out"));
  EXPECT_FALSE(fs::exists(copy.dir() / "5-speeds" / "r.html"));

  fs::remove_all(copy.dir() / "3-invert");
  const test::CommandRun bad = test::Trackride("report " + copy.dir().string());
  EXPECT_EQ(bad.code, 2) << bad.out;
  EXPECT_THAT(bad.out, HasSubstr("3-invert"));
  EXPECT_EQ(std::count(bad.out.begin(), bad.out.end(), '\n'), 1) << bad.out;
  EXPECT_EQ(test::Trackride("report").code, 1);
}

}  // namespace
}  // namespace trackride::reports
