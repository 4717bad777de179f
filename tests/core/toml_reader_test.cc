// The shared TOML reader's positive numbers, names of an enum, parts named once their name is
// read, and the parse of a file's bytes: located at the key, with the message of each way a value
// can be wrong.
#include "core/toml_reader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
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

TEST(TomlTable, APartIsNamedByItsPrefixOnceItsNameIsRead) {
  const toml::table doc = toml::parse("[[part]]\nname = \"b1\"\nmass = 0\n");
  const TomlTable part(*doc["part"].as_array()->front().as_table(), "f.toml", "part.",
                       {"name", "mass"});
  const TomlTable named = part.WithPrefix("part b1.");
  EXPECT_EQ(named.prefix(), "part b1.");
  EXPECT_EQ(&named.table(), &part.table());  // the same table, not a copy
  EXPECT_STREQ(part.Error("name", "taken").what(), "f.toml:2:8: part.name: taken");
  EXPECT_STREQ(named.Error("mass", "too light").what(), "f.toml:3:8: part b1.mass: too light");
  // An absent key is located at its table; so is an error about the table as a whole.
  EXPECT_STREQ(named.Error("spring", "missing").what(), "f.toml:1:1: part b1.spring: missing");
  EXPECT_STREQ(named.TableError("does nothing").what(), "f.toml:1:1: part b1: does nothing");
  // The root's prefix is empty, and so is its name.
  const TomlTable root(doc, "f.toml", "", {"part"});
  EXPECT_EQ(root.TableError("empty").where().field, "");
}

TEST(TomlTable, AFilesBytesParseAsTheFileDoes) {
  const std::string text = "x = 1\ny = = 2\n";
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / "trackride_toml_reader_test.toml";
  std::ofstream(path, std::ios::binary) << text;
  std::string from_file, from_text;
  try {
    ParseTomlFile(path, "f.toml");
  } catch (const InputError& e) {
    from_file = e.what();
  }
  try {
    ParseTomlText(text, "f.toml");
  } catch (const InputError& e) {
    from_text = e.what();
  }
  std::filesystem::remove(path);
  EXPECT_EQ(from_text.rfind("f.toml:2:5: expected valid TOML: ", 0), 0u) << from_text;
  EXPECT_EQ(from_text, from_file);
  EXPECT_EQ(ParseTomlText("x = 1\n", "f.toml")["x"].value<int>(), 1);
}

TEST(TomlNumber, AnIntegerBeyondTwoToThe53IsNaNWithItsDigits) {
  const toml::table doc =
      toml::parse("a = 9007199254740992\nb = -9007199254740993\nc = 0.25\nd = \"1\"\n");
  std::string text;
  EXPECT_EQ(TomlNumber(*doc.get("a"), text), 9007199254740992.0);  // 2^53 is exact
  EXPECT_EQ(text, "9007199254740992");
  const auto b = TomlNumber(*doc.get("b"), text);
  ASSERT_TRUE(b.has_value());
  EXPECT_TRUE(std::isnan(*b));
  EXPECT_EQ(text, "-9007199254740993");
  EXPECT_EQ(TomlNumber(*doc.get("c"), text), 0.25);
  EXPECT_EQ(text, "0.25");
  EXPECT_FALSE(TomlNumber(*doc.get("d"), text).has_value());
}

TEST(TomlTable, AListsNumbersAreReadAsEveryNumberIs) {
  const toml::table doc = toml::parse("x = [1, 9007199254740993]\n");
  const TomlTable t(doc, "f.toml", "", kKeys);
  EXPECT_THROW(
      {
        try {
          t.NumberList("x", 0, 1e30, "speeds in m/s");
        } catch (const InputError& e) {
          EXPECT_STREQ(e.what(), "f.toml:1:9: x: expected speeds in m/s in [0, 1e+30], got 9007199254740993");
          throw;
        }
      },
      InputError);
}

}  // namespace
}  // namespace trackride
