// The names of the resampling methods: the option's and the name a chart's resampling response
// states are the table's.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "ingest/ingest.h"

namespace trackride::ingest {
namespace {

TEST(ResampleMethodNames, TheOptionsAndTheResponseNameTheMethodByTheTable) {
  EXPECT_EQ(kResampleMethodNames.Alternatives(), "linear | pchip");
  // A bundled survey run with a digitised chart.
  const auto survey = std::filesystem::path(TRACKRIDE_SOURCE_DIR) / "samples/shireoaks-drift-road";
  for (const ResampleMethod m : {ResampleMethod::kLinear, ResampleMethod::kPchip}) {
    const std::string name(kResampleMethodNames.Name(m));
    SCOPED_TRACE(name);
    EXPECT_EQ(kResampleMethodNames.Parse(name), m);
    IngestOptions o;
    o.resample = m;
    EXPECT_EQ(o.ToJson()["resample"], name);
    bool any_chart = false;
    for (const IngestedChannel& c : IngestSurvey(survey, o).channels) {
      if (!c.channel.resampling) continue;
      any_chart = true;
      EXPECT_EQ(c.channel.resampling->method, m);
    }
    EXPECT_TRUE(any_chart);
  }
}

}  // namespace
}  // namespace trackride::ingest
