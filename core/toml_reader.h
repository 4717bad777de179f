// Reading trackride's TOML data files (criteria, vehicle classes) with located errors: every
// problem is one InputError naming the file, line, column and the key's full name, and a key
// that is not allowed is named as unknown (with the closest allowed key) before any missing
// key is reported.
#pragma once

#include <toml++/toml.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/enum_names.h"
#include "core/error.h"

namespace trackride {

// Parses a whole TOML file. Throws InputError (file, line, column) if it cannot be read or
// is not TOML. `display` is the path used in messages.
toml::table ParseTomlFile(const std::filesystem::path& path, const std::string& display);
// The same for a file's bytes already read (a vehicle file, whose text is also hashed).
toml::table ParseTomlText(std::string_view text, const std::string& display);

// A TOML integer or float as a double, nullopt for another node; `text` is the value as a
// message gives it. An integer beyond 2^53 has no exact double (none is a plausible value of any
// key here): it is NaN, which every range refuses, with its digits as the text.
std::optional<double> TomlNumber(const toml::node& node, std::string& text);

class TomlTable {
 public:
  // `prefix` is prepended to key names in messages ("vehicle_class.", "occupant[2].").
  // Throws for the first key of `table` not in `allowed`.
  TomlTable(const toml::table& table, std::string file, std::string prefix,
            std::initializer_list<const char*> allowed);
  TomlTable(const toml::table& table, std::string file, std::string prefix,
            std::span<const char* const> allowed);

  // An error about `key`, at its value, or at the table if the key is absent.
  InputError Error(const std::string& key, const std::string& problem) const;
  // An error about the table as a whole (a combination of keys), at the table, named by the
  // prefix without its final ".".
  InputError TableError(const std::string& problem) const;
  // The same table, its keys already checked, with another prefix: a part's name once it is
  // read ("body.", then "body B1.").
  TomlTable WithPrefix(std::string prefix) const;
  const toml::node* Get(const std::string& key) const { return table_.get(key); }
  bool Has(const std::string& key) const { return table_.contains(key); }

  std::string String(const std::string& key) const;  // required, non-empty
  std::optional<std::string> OptionalString(const std::string& key) const;
  // A string that names something and is printed (a name, a column, a file): as String, and
  // without control characters (a newline or an escape sequence in a name is a slip).
  std::string Name(const std::string& key) const;
  std::optional<std::string> OptionalName(const std::string& key) const;
  bool Bool(const std::string& key) const;
  std::optional<bool> OptionalBool(const std::string& key) const;
  // A finite number (TOML integer or float) in [lo, hi]; `what` says what it is, with its unit.
  double Number(const std::string& key, double lo, double hi, const std::string& what) const;
  // A finite number whose range the reader checks afterwards, with others (synth's spec).
  std::optional<double> OptionalNumber(const std::string& key, const std::string& what) const;
  double Number(const std::string& key, const std::string& what) const;
  std::optional<double> OptionalNumber(const std::string& key, double lo, double hi,
                                       const std::string& what) const;
  // A finite number > 0 (TOML integer or float), for a value bounded only by its sign; `what`
  // as for Number.
  double PositiveNumber(const std::string& key, const std::string& what) const;
  // A TOML integer in [lo, hi] (never read through a double).
  std::int64_t Integer(const std::string& key, std::int64_t lo, std::int64_t hi) const;
  std::vector<double> NumberList(const std::string& key, double lo, double hi, const std::string& what) const;
  std::vector<std::string> StringList(const std::string& key) const;
  // A name of one of `names`' values (core/enum_names.h), read as Name; another is refused with
  // names.Unknown (its "did you mean" and the list of names).
  template <typename E, std::size_t N>
  E Enum(const std::string& key, const EnumNames<E, N>& names) const {
    const std::string word = Name(key);
    const auto value = names.Parse(word);
    if (!value) throw Error(key, names.Unknown(key, word));
    return *value;
  }
  // A required sub-table, and an array of tables (empty if the key is absent and !required).
  TomlTable Table(const std::string& key, std::initializer_list<const char*> allowed) const;
  std::vector<const toml::table*> Tables(const std::string& key, bool required) const;

  const std::string& file() const { return file_; }
  const std::string& prefix() const { return prefix_; }
  const toml::table& table() const { return table_; }

 private:
  const toml::table& table_;
  std::string file_;
  std::string prefix_;
};

// The allowed word closest to `word` by edit distance, if it is close enough to be a slip
// (at most a third of its letters, and at most 3 edits). For "did you mean ..." messages.
std::optional<std::string> ClosestWord(const std::string& word, const std::vector<std::string>& allowed);
// "; did you mean \"x\"?" for the ClosestWord x of `word`, or "" if none is close.
std::string DidYouMean(const std::string& word, const std::vector<std::string>& allowed);

// What is wrong with `v` as a name (TomlTable::Name): empty, or holding a control character;
// nullopt if nothing is.
std::optional<std::string> NameProblem(const std::string& v);
// "expected WHAT in [LO, HI], got GOT": the message of a number outside its range.
std::string OutOfRangeProblem(const std::string& what, double lo, double hi,
                              const std::string& got);

}  // namespace trackride
