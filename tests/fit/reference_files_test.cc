// A bad reference file (data/references/*.toml) is refused with the key, its line and what was
// expected; a key the format does not have is refused as unknown.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "fit/references.h"

namespace trackride::fit {
namespace {

const char kPowerReference[] =
    "[[reference]]\n"
    "id = \"x\"\n"
    "label = \"x\"\n"
    "quantity = \"cross_level\"\n"
    "form = \"power\"\n"
    "n = 2\n"
    "a = 1e-8\n"
    "a_unit = \"m^2 (cycles/m)^1\"\n"
    "citation = \"c\"\n"
    "confirmed = true\n"
    "estimate = false\n";

// The message of loading a folder holding one file of `text`, or "" if it loads.
std::string LoadProblem(const std::string& text) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("trackride_fit_reference_files_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "r.toml") << text;
  std::string problem;
  try {
    LoadReferences(dir);
  } catch (const InputError& e) {
    problem = e.what();
    const std::string prefix = (dir / "r.toml").string() + ":";
    if (problem.rfind(prefix, 0) == 0) problem = problem.substr(prefix.size());
  }
  std::filesystem::remove_all(dir);
  return problem;
}

// kPowerReference with the line starting `key = ` replaced by `line` ("" drops it).
std::string With(const std::string& key, const std::string& line) {
  std::string t = kPowerReference;
  const std::size_t at = t.find("\n" + key + " = ") + 1;
  const std::size_t end = t.find('\n', at) + 1;
  return t.replace(at, end - at, line.empty() ? "" : line + "\n");
}

struct Case {
  std::string text;
  std::string problem;  // "" if the file loads
};

void ExpectProblems(const std::vector<Case>& cases) {
  for (const Case& c : cases) EXPECT_EQ(LoadProblem(c.text), c.problem) << c.text;
}

TEST(ReferenceFiles, AGoodOneLoadsAndAMisspeltQuantityOrFormGetsTheClosestName) {
  ExpectProblems({{kPowerReference, ""},
                  {With("quantity", "quantity = \"cross_levle\""),
                   "4:12: quantity: unknown quantity \"cross_levle\"; did you mean \"cross_level\"?; expected "
                   "cross_level | vertical_profile | lateral_alignment | gauge"},
                  {With("form", "form = \"powr\""),
                   "5:8: form: unknown form \"powr\"; did you mean \"power\"?; expected power | fra_profile"}});
}

TEST(ReferenceFiles, NumbersStringsAndFlagsAreCheckedAtTheirKey) {
  ExpectProblems({{With("n", "n = -2"), "6:5: n: expected exponent n > 0, got -2"},
                  {With("n", "n = \"two\""), "6:5: n: expected a number (exponent n)"},
                  {With("n", ""), "1:1: n: expected this key (exponent n)"},
                  {With("a_unit", "a_unit = \"m^2 (cycles/m)^3\""),
                   "8:10: a_unit: expected \"m^2 (cycles/m)^1\" for n = 2"},
                  {With("label", ""), "1:1: label: expected this key (a string)"},
                  {With("label", "label = \"\""), "3:9: label: expected a non-empty string"},
                  {With("confirmed", "confirmed = 1"), "10:13: confirmed: expected true or false"},
                  {std::string(kPowerReference) + kPowerReference, "13:6: id: expected a unique id, \"x\" repeats"}});
}

TEST(ReferenceFiles, AnUnknownKeyOrNoReferenceIsRefused) {
  ExpectProblems({{With("estimate", "estimate = false\nestimated = true"),
                   "12:1: estimated: unknown key; did you mean \"estimate\"?"},
                  {"title = \"t\"\n" + std::string(kPowerReference),
                   "1:1: title: unknown key; expected one of reference"},
                  {"", "1:1: reference: expected at least one [[reference]] table"},
                  {"[reference]\nid = \"x\"\n", "1:1: reference: expected [[reference]] tables"}});
}

}  // namespace
}  // namespace trackride::fit
