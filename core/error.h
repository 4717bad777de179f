// Errors and exit codes shared by every trackride stage and subcommand.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace trackride {

// Process exit codes, used by every subcommand (documented in README.md).
enum class ExitCode : int {
  kOk = 0,            // success
  kUsage = 1,         // bad command line: unknown option, missing argument
  kBadInput = 2,      // bad input data or option value: an InputError
  kPartialBatch = 3,  // a batch finished but some of its items failed
  kInternal = 4,      // a bug in trackride (an unexpected exception): please report it
};

// Where a piece of bad input is. Every member is optional: an empty file or field, or a
// zero line or column, is left out of the message.
struct InputLocation {
  std::string file;       // path as the user gave it (or relative to the survey folder)
  std::int64_t line = 0;  // 1-based line in `file`
  int column = 0;         // 1-based column (CSV field index, or TOML character column)
  std::string field;      // manifest key, CSV column name or command-line option
  // `field` is a library's quantity (ValueError), which a command names by its option
  // (WithOptionNames) even where a stage has added the file the quantity was applied to.
  bool quantity = false;
};

// Bad input data: a malformed file, an impossible value, an option out of range.
// what() is one line: "FILE:LINE:COLUMN: FIELD: expected ...", with control characters from
// any part escaped (EscapeControl).
class InputError : public std::runtime_error {
 public:
  InputError(InputLocation where, const std::string& problem);

  const InputLocation& where() const { return where_; }
  // The problem alone, without the location prefix.
  const std::string& problem() const { return problem_; }

 private:
  InputLocation where_;
  std::string problem_;
};

// Shorthand for an error about an option or setting that has no file: field only. The command
// layer names the option as typed ("--speed-kmh"); a library names the quantity (ValueError).
InputError OptionError(const std::string& option, const std::string& problem);

// A value a library cannot take, named as the library knows it: the field of its options
// struct or the argument ("f_min_hz"), never a command-line option. `problem` says what was
// expected and gives the value, in the quantity's unit ("expected a frequency > 0 Hz, got 0").
// A command that read the value from an option names that option instead (WithOptionNames).
InputError ValueError(const std::string& quantity, const std::string& problem);

// A quantity a library names in its errors and the option a command read it from, as the user
// typed it: {"v_max_mps", "--v-max-kmh"}.
struct OptionName {
  std::string quantity;
  std::string option;
};
using OptionNames = std::vector<OptionName>;

// `e` naming the option of `names` its quantity was read from, if it is about one: a ValueError
// (with or without the file a stage added), or an error with no file whose field is the
// quantity. Any other error is returned unchanged.
InputError NamedByOption(const InputError& e, const OptionNames& names);

// Formats a location as "file:line:column: field: " (parts that are unknown are omitted).
std::string FormatLocation(const InputLocation& where);

// `text` with every control character (below U+0020, and U+007F) written as an escape: "\n",
// "\r", "\t", otherwise "\xHH". A name or value read from a file is printed through it, so
// that it cannot move the terminal's cursor, change its colours or split a one-line message.
std::string EscapeControl(std::string_view text);
// True if `text` holds a control character (EscapeControl would change it).
bool HasControl(std::string_view text);

// Runs `f`; an InputError about an option "--name" (no file) is rethrown as about
// "--<prefix>name": a stage's option as `trackride process` spells it ("--psd.overlap").
// `--data-dir` is every stage's, spelled without a prefix.
template <typename F>
auto WithOptionPrefix(const std::string& prefix, F f) -> decltype(f()) {
  try {
    return f();
  } catch (const InputError& e) {
    if (prefix.empty() || !e.where().file.empty() || e.where().field.rfind("--", 0) != 0 ||
        e.where().field == "--data-dir") {
      throw;
    }
    InputLocation where = e.where();
    where.field = "--" + prefix + where.field.substr(2);
    throw InputError(where, e.problem());
  }
}

// Runs `f`; an InputError about the quantity of one of `names` (NamedByOption) is rethrown
// naming that option instead. Other errors pass unchanged: a quantity no option sets keeps the
// library's name. Inside WithOptionPrefix, the options are given without the prefix.
template <typename F>
auto WithOptionNames(const OptionNames& names, F f) -> decltype(f()) {
  try {
    return f();
  } catch (const InputError& e) {
    InputError named = NamedByOption(e, names);
    if (named.where().field == e.where().field) throw;  // unchanged: rethrown as it is (its type too)
    throw named;
  }
}

}  // namespace trackride
