// The report's text helpers: each context text from input files can land in, numbers for
// people, and the reference spectra drawn beside the road's.
#include "reports/html.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "core/artefact.h"
#include "reports/reference_curves.h"
#include "reports/report_page.h"

namespace trackride::reports {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

TEST(Escaping, MarkupInTextBecomesCharacterReferences) {
  EXPECT_EQ(Esc("<script>a & b</script>"), "&lt;script&gt;a &amp; b&lt;/script&gt;");
  EXPECT_EQ(Esc("x\" onerror='y'"), "x&quot; onerror=&#39;y&#39;");
  EXPECT_EQ(Esc("Ellington, Main arterial road (1983)"), "Ellington, Main arterial road (1983)");
}

TEST(Escaping, JsonInAScriptElementCannotEndIt) {
  const Json j{{"road", "</script><script>alert(1)</script> & <!-- \u2028"}};
  const std::string text = JsonForScript(j);
  EXPECT_THAT(text, Not(HasSubstr("<")));
  EXPECT_THAT(text, Not(HasSubstr(">")));
  EXPECT_THAT(text, Not(HasSubstr("&")));
  EXPECT_EQ(Json::parse(text), j);  // what JSON.parse reads back
}

TEST(Escaping, TextInACssStringCannotEndItOrTheStyleElement) {
  const std::string css = CssString("a\"; } </style><script>x</script> \\ road");
  EXPECT_THAT(css, Not(HasSubstr("\"")));
  EXPECT_THAT(css, Not(HasSubstr("<")));
  EXPECT_THAT(css, Not(HasSubstr("}")));
  EXPECT_THAT(css, HasSubstr("a\\22 "));  // the quote as a hex escape ended by its space
  EXPECT_EQ(CssString("Blidworth Abdy seam 1982"), "Blidworth Abdy seam 1982");
}

TEST(Numbers, AFailingMarginNeverReadsAsOne) {
  EXPECT_EQ(MarginText(0.99996), "0.9999");
  EXPECT_EQ(MarginText(0.9984781991572558), "0.9984");
  EXPECT_EQ(MarginText(1.0007208), "1.000");
  EXPECT_EQ(MarginText(42.2273), "42.22");
  EXPECT_EQ(MarginText(NAN), "n/a");
}

TEST(Numbers, CoefficientsInScientificFormWithTrueSuperscripts) {
  EXPECT_EQ(SciHtml(5.965823981623315e-08), "5.97&#8239;\u00d7&#8239;10<sup>\u22128</sup>");
  EXPECT_EQ(SciHtml(9.9996e-08),
            "1&#8239;\u00d7&#8239;10<sup>\u22127</sup>");  // rounds into the next decade
  EXPECT_EQ(SciHtml(0.25), "0.25");
  EXPECT_EQ(SciText(2.76e-06), "2.76\u00d710\u207b\u2076");
  EXPECT_EQ(UnitHtml("m^2 (cycles/m)^3"), "m<sup>2</sup> (cycles/m)<sup>3</sup>");
  EXPECT_EQ(UnitText("rad^2/(cycles/m)"), "rad\u00b2/(cycles/m)");
  EXPECT_EQ(UnitText("m/s2"), "m/s\u00b2");
}

// The FRA form against its own asymptotes, derived independently in the data file's comments:
// class 1 vertical, a2 = 1e-4 k A / (2 pi) = 4.817e-06 below the break, a4 = 8.295e-08 above.
TEST(ReferenceCurves, TheFraFormFollowsItsAsymptotesOnEitherSideOfTheBreak) {
  std::vector<std::string> missing;
  const ReferenceCurves r =
      LoadReferenceCurves(std::filesystem::path(TRACKRIDE_SOURCE_DIR) / "data" / "references",
                          {{"fra_classes.toml", "fra-class-1-vertical"},
                           {"thesis_mine.toml", "thesis-vertical-concrete"},
                           {"thesis_mine.toml", "no-such-reference"}},
                          missing);
  ASSERT_EQ(r.curves.size(), 2u);
  EXPECT_THAT(missing, ::testing::ElementsAre("thesis_mine.toml: no-such-reference"));
  const ReferenceSpectrum& fra = r.curves[0];
  EXPECT_NEAR(fra.DensityAt(0.001) * 0.001 * 0.001 / 4.817e-06, 1, 1e-3);
  EXPECT_NEAR(fra.DensityAt(10) * 1e4 / 8.295e-08, 1, 1e-3);
  EXPECT_DOUBLE_EQ(r.curves[1].DensityAt(0.5), 5e-8 / std::pow(0.5, 4));
  EXPECT_EQ(r.files.size(), 2u);  // each file read once, with its hash
}

}  // namespace
}  // namespace trackride::reports
