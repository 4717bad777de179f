// How an error naming a library's quantity comes to name the option a command read it from.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/artefact.h"
#include "core/error.h"

namespace trackride {
namespace {

// The error WithOptionNames rethrows, as what() and field.
InputError RenamedError(const std::vector<OptionName>& names, const InputError& thrown) {
  try {
    WithOptionNames(names, [&] { throw thrown; });
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "nothing thrown";
  return thrown;
}

TEST(OptionNames, AQuantityIsNamedByTheOptionItWasReadFrom) {
  const InputError e =
      RenamedError({{"f_min_hz", "--f-min-hz"}, {"v_max_mps", "--v-max-kmh"}},
                   ValueError("v_max_mps", "expected a speed above 0.5 m/s, got 0.3 m/s"));
  EXPECT_EQ(e.where().field, "--v-max-kmh");
  EXPECT_EQ(e.problem(), "expected a speed above 0.5 m/s, got 0.3 m/s");
  EXPECT_STREQ(e.what(), "--v-max-kmh: expected a speed above 0.5 m/s, got 0.3 m/s");
}

TEST(OptionNames, OtherErrorsPassUnchanged) {
  const std::vector<OptionName> names{{"speed_mps", "--speed-mph"}};
  // A quantity no option sets keeps the library's name.
  EXPECT_STREQ(RenamedError(names, ValueError("tolerance", "expected (0, 1e-3), got 1")).what(),
               "tolerance: expected (0, 1e-3), got 1");
  // A field of a file is the file's, whatever its name.
  EXPECT_STREQ(
      RenamedError(names, InputError({.file = "c.json", .field = "speed_mps"}, "expected > 0"))
          .what(),
      "c.json: speed_mps: expected > 0");
  // An error that already names an option (a library not yet moved to ValueError).
  EXPECT_STREQ(RenamedError(names, OptionError("--overlap", "expected [0, 1)")).what(),
               "--overlap: expected [0, 1)");
}

TEST(OptionNames, InsideAPrefixTheOptionIsSpelledAsProcessSpellsIt) {
  const auto run = [](const InputError& thrown) {
    try {
      WithOptionPrefix("speeds.", [&] {
        WithOptionNames({{"hi_hz", "--bands-hz"}}, [&] { throw thrown; });
      });
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("nothing thrown");
  };
  EXPECT_EQ(run(ValueError("hi_hz", "expected a band, got 1.1 to 1.2 Hz")),
            "--speeds.bands-hz: expected a band, got 1.1 to 1.2 Hz");
  EXPECT_EQ(run(OptionError("--refine-mph", "must divide 1 mph")),
            "--speeds.refine-mph: must divide 1 mph");
  EXPECT_EQ(run(ValueError("max_iterations", "expected [10, 10000]")),
            "max_iterations: expected [10, 10000]");
}

TEST(OptionNames, AQuantityIsNamedByItsOptionWhereAStageAddedItsInputFile) {
  // A stage names the channel a value was applied to: the quantity is still the option's.
  const InputError stage_error = [] {
    const InputError e = ValueError("segment_m", "expected a segment no longer than 92 m");
    InputLocation where = e.where();
    where.file = "1-ingest/cross-level.json";
    return InputError(where, e.problem());
  }();
  const InputError e = NamedByOption(stage_error, {{"segment_m", "--segment-m"}});
  EXPECT_STREQ(e.what(), "1-ingest/cross-level.json: --segment-m: expected a segment no longer than 92 m");
  EXPECT_FALSE(e.where().quantity);
  // Once named, it is an option's error: WithOptionPrefix spells it as process does.
  EXPECT_EQ(e.where().field, "--segment-m");
}

TEST(OptionNames, AnErrorItDoesNotRenameKeepsItsType) {
  // A folder refused as a whole (ForeignFileError) must stay one through the command's names.
  EXPECT_THROW(WithOptionNames({{"segment_m", "--segment-m"}},
                               [] { throw ForeignFileError({.file = "index.json", .field = "items"}, "another write"); }),
               ForeignFileError);
}

TEST(OptionNames, AValueIsReturnedThrough) {
  EXPECT_EQ(WithOptionNames({}, [] { return 42; }), 42);
}

}  // namespace
}  // namespace trackride
