// The shared TOML reader's positive numbers and names of an enum: located at the key, with the
// message of each way a value can be wrong.
#include "core/toml_reader.h"

#include <gtest/gtest.h>

#include <string>

#include "core/enum_names.h"

namespace trackride {
namespace {

enum class Colour { kRed, kGreen };
inline constexpr auto kColourNames = MakeEnumNames<Colour>({{Colour::kRed, "red"}, {Colour::kGreen, "green"}});

constexpr const char* kKeys[] = {"x", "colour"};

// The message of reading `text` as a table with `read`, or "" if it reads.
template <typename F>
std::string Problem(const std::string& text, F read) {
  const toml::table doc = toml::parse(text);
  const TomlTable t(doc, "f.toml", "", kKeys);
  try {
    read(t);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(TomlTable, APositiveNumberIsAFiniteNumberAboveZero) {
  const auto x = [](const TomlTable& t) { return t.PositiveNumber("x", "length in m"); };
  EXPECT_EQ(Problem("x = 2", x), "");
  EXPECT_EQ(Problem("x = 0.5", x), "");
  EXPECT_EQ(Problem("colour = \"red\"", x), "f.toml:1:1: x: expected this key (length in m)");
  EXPECT_EQ(Problem("x = \"2\"", x), "f.toml:1:5: x: expected a number (length in m)");
  EXPECT_EQ(Problem("x = 0", x), "f.toml:1:5: x: expected length in m > 0, got 0");
  EXPECT_EQ(Problem("x = -1.5", x), "f.toml:1:5: x: expected length in m > 0, got -1.5");
  EXPECT_EQ(Problem("x = inf", x), "f.toml:1:5: x: expected length in m > 0, got inf");
  EXPECT_EQ(Problem("x = 9007199254740993", x), "f.toml:1:5: x: expected length in m > 0, got 9007199254740993");
}

TEST(TomlTable, AnEnumIsOneOfItsNamesWithTheClosestOneForASlip) {
  const auto colour = [](const TomlTable& t) { return t.Enum("colour", kColourNames); };
  EXPECT_EQ(Problem("colour = \"green\"", colour), "");
  EXPECT_EQ(Problem("colour = \"gren\"", colour),
            "f.toml:1:10: colour: unknown colour \"gren\"; did you mean \"green\"?; expected red | green");
  EXPECT_EQ(Problem("colour = 3", colour), "f.toml:1:10: colour: expected a non-empty string");
  EXPECT_EQ(Problem("x = 1", colour), "f.toml:1:1: colour: expected this key (a string)");
}

}  // namespace
}  // namespace trackride
