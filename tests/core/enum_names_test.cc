#include "core/enum_names.h"

#include <gtest/gtest.h>

#include <array>
#include <string>

#include "core/artefact.h"
#include "core/hdf5_table.h"
#include "core/roughness.h"
#include "core/toml_reader.h"
#include "core/track.h"
#include "core/units.h"

namespace trackride {
namespace {

enum class Shade { kLight, kMid, kDark };
using ShadeEntries = std::array<EnumName<Shade>, 3>;

inline constexpr auto kShadeNames =
    MakeEnumNames<Shade>({{Shade::kLight, "light"}, {Shade::kMid, "mid"}, {Shade::kDark, "dark"}});

// Every value comes back from its name, and every name from its value.
template <typename Table>
void ExpectRoundTrip(const Table& names) {
  for (const auto& [value, name] : names) {
    EXPECT_EQ(names.Name(value), name);
    ASSERT_TRUE(names.Parse(name).has_value()) << name;
    EXPECT_EQ(*names.Parse(name), value) << name;
  }
}

TEST(EnumNames, EveryValueRoundTripsThroughItsName) {
  ExpectRoundTrip(kShadeNames);
  ExpectRoundTrip(kQuantityNames);
  ExpectRoundTrip(kInstrumentNames);
  ExpectRoundTrip(kFitQualityNames);
  ExpectRoundTrip(kDimensionNames);
  ExpectRoundTrip(kDataFormatNames);
  EXPECT_EQ(kInstrumentNames.size(), 5u);
  EXPECT_EQ(QuantityName(Quantity::kLateralAlignment), "lateral_alignment");
  EXPECT_EQ(ParseInstrument("axle_accelerometer"), Instrument::kAxleAccelerometer);
}

TEST(EnumNames, ParsesOnlyTheExactName) {
  EXPECT_FALSE(kShadeNames.Parse("Light").has_value());  // case matters
  EXPECT_FALSE(kShadeNames.Parse("").has_value());
  EXPECT_FALSE(kShadeNames.Parse("mid ").has_value());
  EXPECT_EQ(kShadeNames.Name(static_cast<Shade>(7)), "?");
}

TEST(EnumNames, ListsTheNamesAsMessagesDo) {
  EXPECT_EQ(kShadeNames.Alternatives(), "light | mid | dark");
  EXPECT_EQ(kShadeNames.Names(), (std::vector<std::string>{"light", "mid", "dark"}));
  EXPECT_EQ(AllQuantityNames(), "cross_level | vertical_profile | lateral_alignment | gauge");
  EXPECT_EQ(AllInstrumentNames(), "tilt | gradient | mid_chord | axle_accelerometer | direct");
  EXPECT_EQ(kFitQualityNames.Alternatives(), "good | doubtful | rejected");
}

TEST(EnumNames, NamesAnUnknownNameWithTheClosestOne) {
  EXPECT_EQ(
      kQuantityNames.Unknown("quantity", "cross_levle"),
      "unknown quantity \"cross_levle\"; did you mean \"cross_level\"?; expected cross_level | "
      "vertical_profile | lateral_alignment | gauge");
  EXPECT_EQ(kShadeNames.Unknown("shade", "purple"),
            "unknown shade \"purple\"; expected light | mid | dark");
  // The message ingest has always given for a quantity.
  const std::string word = "vertical_profil";
  EXPECT_EQ(kQuantityNames.Unknown("quantity", word), "unknown quantity \"" + word + "\"" +
                                                          DidYouMean(word, QuantityNames()) +
                                                          "; expected " + AllQuantityNames());
}

TEST(EnumNames, ReadsAJsonMemberByName) {
  const Json j{{"verdict", "doubtful"}, {"law", "bent"}};
  EXPECT_EQ(JsonEnum(j, "verdict", "fits.json", "fits[].", kFitQualityNames),
            FitQuality::kDoubtful);
  try {
    JsonEnum(j, "law", "fits.json", "fits[].", kRoughnessLawNames);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().field, "fits[].law");
    EXPECT_EQ(e.problem(), "expected power | broken");
  }
}

// The check every table passes when it compiles: MakeEnumNames refuses the tables below.
static_assert(ListsEachEnumeratorOnce(ShadeEntries{
    {{Shade::kLight, "light"}, {Shade::kMid, "mid"}, {Shade::kDark, "dark"}}}));
static_assert(!ListsEachEnumeratorOnce(  // a value twice
    ShadeEntries{{{Shade::kLight, "light"}, {Shade::kLight, "mid"}, {Shade::kDark, "dark"}}}));
static_assert(!ListsEachEnumeratorOnce(  // a name twice
    ShadeEntries{{{Shade::kLight, "light"}, {Shade::kMid, "light"}, {Shade::kDark, "dark"}}}));
static_assert(!ListsEachEnumeratorOnce(  // out of declaration order
    ShadeEntries{{{Shade::kMid, "mid"}, {Shade::kLight, "light"}, {Shade::kDark, "dark"}}}));
static_assert(!ListsEachEnumeratorOnce(  // an empty name
    ShadeEntries{{{Shade::kLight, "light"}, {Shade::kMid, ""}, {Shade::kDark, "dark"}}}));
static_assert(!ListsEachEnumeratorOnce(  // the last enumerator missing
    std::array<EnumName<Shade>, 2>{{{Shade::kLight, "light"}, {Shade::kMid, "mid"}}}));
static_assert(!ListsEachEnumeratorOnce(  // one in the middle missing
    std::array<EnumName<Shade>, 2>{{{Shade::kLight, "light"}, {Shade::kDark, "dark"}}}));
static_assert(enum_names_detail::IsEnumerator<Shade::kDark>());
static_assert(!enum_names_detail::IsEnumerator<static_cast<Shade>(3)>());
static_assert(kShadeNames.Name(Shade::kMid) == "mid" && kShadeNames.Parse("dark") == Shade::kDark);

}  // namespace
}  // namespace trackride
