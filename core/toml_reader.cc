#include "core/toml_reader.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/artefact.h"

namespace trackride {
namespace {

InputLocation At(const std::string& file, const toml::source_region& src, const std::string& field) {
  return {.file = file,
          .line = static_cast<std::int64_t>(src.begin.line),
          .column = static_cast<int>(src.begin.column),
          .field = field};
}

std::size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

}  // namespace

std::optional<double> TomlNumber(const toml::node& node, std::string& text) {
  if (const auto* i = node.as_integer()) {
    const std::int64_t x = i->get();
    if (x > (std::int64_t{1} << 53) || x < -(std::int64_t{1} << 53)) {
      text = std::to_string(x);
      return std::numeric_limits<double>::quiet_NaN();
    }
    text = FormatDouble(static_cast<double>(x));
    return static_cast<double>(x);
  }
  if (const auto* f = node.as_floating_point()) {
    text = FormatDouble(f->get());
    return f->get();
  }
  return std::nullopt;
}

std::string OutOfRangeProblem(const std::string& what, double lo, double hi,
                              const std::string& got) {
  return "expected " + what + " in [" + FormatDouble(lo) + ", " + FormatDouble(hi) + "], got " +
         got;
}

std::optional<std::string> NameProblem(const std::string& v) {
  if (v.empty()) return "expected a non-empty string";
  if (HasControl(v)) {
    return "expected a name without control characters (newline, tab, escape), got \"" + v + "\"";
  }
  return std::nullopt;
}

std::optional<std::string> ClosestWord(const std::string& word, const std::vector<std::string>& allowed) {
  std::optional<std::string> best;
  std::size_t best_d = 0;
  for (const std::string& a : allowed) {
    const std::size_t d = EditDistance(word, a);
    if (!best || d < best_d) {
      best = a;
      best_d = d;
    }
  }
  if (!best || best_d == 0 || best_d > 3 || 3 * best_d > std::max(word.size(), best->size())) return std::nullopt;
  return best;
}

std::string DidYouMean(const std::string& word, const std::vector<std::string>& allowed) {
  const auto close = ClosestWord(word, allowed);
  return close ? "; did you mean \"" + *close + "\"?" : "";
}

namespace {

// The table `parse` gives, or an InputError at the place the TOML parser stopped.
template <typename Parse>
toml::table ParsedOrThrow(const std::string& display, Parse parse) {
  try {
    return parse();
  } catch (const toml::parse_error& e) {
    throw InputError(At(display, e.source(), ""),
                     "expected valid TOML: " + std::string(e.description()));
  }
}

}  // namespace

toml::table ParseTomlFile(const std::filesystem::path& path, const std::string& display) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw InputError({.file = display}, "expected a TOML file");
  return ParsedOrThrow(display, [&] { return toml::parse_file(path.string()); });
}

toml::table ParseTomlText(std::string_view text, const std::string& display) {
  return ParsedOrThrow(display, [&] { return toml::parse(text, display); });
}

TomlTable::TomlTable(const toml::table& table, std::string file, std::string prefix,
                     std::initializer_list<const char*> allowed)
    : TomlTable(table, std::move(file), std::move(prefix),
                std::span<const char* const>(allowed.begin(), allowed.size())) {}

TomlTable::TomlTable(const toml::table& table, std::string file, std::string prefix,
                     std::span<const char* const> allowed)
    : table_(table), file_(std::move(file)), prefix_(std::move(prefix)) {
  const std::vector<std::string> names(allowed.begin(), allowed.end());
  for (const auto& [key, node] : table_) {
    const std::string k(key.str());
    if (std::find(names.begin(), names.end(), k) != names.end()) continue;
    std::string problem = "unknown key";
    if (const auto close = ClosestWord(k, names)) problem += "; did you mean \"" + *close + "\"?";
    else {
      std::string list;
      for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
      problem += "; expected one of " + list;
    }
    throw InputError(At(file_, key.source(), prefix_ + k), problem);
  }
}

InputError TomlTable::Error(const std::string& key, const std::string& problem) const {
  const toml::node* node = table_.get(key);
  return InputError(At(file_, node ? node->source() : table_.source(), prefix_ + key), problem);
}

InputError TomlTable::TableError(const std::string& problem) const {
  std::string name = prefix_;
  if (!name.empty() && name.back() == '.') name.pop_back();
  return InputError(At(file_, table_.source(), name), problem);
}

TomlTable TomlTable::WithPrefix(std::string prefix) const {
  TomlTable t = *this;
  t.prefix_ = std::move(prefix);
  return t;
}

std::optional<std::string> TomlTable::OptionalString(const std::string& key) const {
  const toml::node* node = Get(key);
  if (node == nullptr) return std::nullopt;
  const auto v = node->value<std::string>();
  if (!v || v->empty()) throw Error(key, "expected a non-empty string");
  return v;
}

std::string TomlTable::String(const std::string& key) const {
  const auto v = OptionalString(key);
  if (!v) throw Error(key, "expected this key (a string)");
  return *v;
}

std::optional<std::string> TomlTable::OptionalName(const std::string& key) const {
  auto v = OptionalString(key);
  if (v) {
    if (const auto problem = NameProblem(*v)) throw Error(key, *problem);
  }
  return v;
}

std::string TomlTable::Name(const std::string& key) const {
  const auto v = OptionalName(key);
  if (!v) throw Error(key, "expected this key (a string)");
  return *v;
}

std::optional<bool> TomlTable::OptionalBool(const std::string& key) const {
  const toml::node* node = Get(key);
  if (node == nullptr) return std::nullopt;
  if (!node->is_boolean()) throw Error(key, "expected true or false");
  return node->as_boolean()->get();
}

bool TomlTable::Bool(const std::string& key) const {
  const auto v = OptionalBool(key);
  if (!v) throw Error(key, "expected this key (true or false)");
  return *v;
}

namespace {

// The number `node` of `t`'s `key` holds (TomlNumber), its text in `text`; throws if it is none.
double NumberIn(const TomlTable& t, const std::string& key, const toml::node& node, const std::string& what,
                std::string& text) {
  const auto v = TomlNumber(node, text);
  if (!v) throw t.Error(key, "expected a number (" + what + ")");
  return *v;
}

}  // namespace

std::optional<double> TomlTable::OptionalNumber(const std::string& key, double lo, double hi,
                                                const std::string& what) const {
  const toml::node* node = Get(key);
  if (node == nullptr) return std::nullopt;
  std::string text;
  const double v = NumberIn(*this, key, *node, what, text);
  if (!std::isfinite(v) || v < lo || v > hi) throw Error(key, OutOfRangeProblem(what, lo, hi, text));
  return v;
}

std::optional<double> TomlTable::OptionalNumber(const std::string& key, const std::string& what) const {
  const toml::node* node = Get(key);
  if (node == nullptr) return std::nullopt;
  std::string text;
  const double v = NumberIn(*this, key, *node, what, text);
  if (!std::isfinite(v)) {
    // TomlNumber gives NaN for an integer beyond 2^53 (no exact double): say which bound it broke.
    const char* bound = node->is_integer() ? "a number within +-2^53" : "a finite number";
    throw Error(key, std::string("expected ") + bound + " (" + what + "), got " + text);
  }
  return v;
}

double TomlTable::Number(const std::string& key, const std::string& what) const {
  const auto v = OptionalNumber(key, what);
  if (!v) throw Error(key, "expected this key (" + what + ")");
  return *v;
}

double TomlTable::PositiveNumber(const std::string& key, const std::string& what) const {
  const toml::node* node = Get(key);
  if (node == nullptr) throw Error(key, "expected this key (" + what + ")");
  std::string text;
  const double v = NumberIn(*this, key, *node, what, text);
  if (!std::isfinite(v) || !(v > 0)) throw Error(key, "expected " + what + " > 0, got " + text);
  return v;
}

double TomlTable::Number(const std::string& key, double lo, double hi, const std::string& what) const {
  const auto v = OptionalNumber(key, lo, hi, what);
  if (!v) throw Error(key, "expected this key (" + what + ")");
  return *v;
}

std::int64_t TomlTable::Integer(const std::string& key, std::int64_t lo, std::int64_t hi) const {
  const toml::node* node = Get(key);
  if (node == nullptr) throw Error(key, "expected this key (an integer)");
  const auto* i = node->as_integer();
  if (i == nullptr) throw Error(key, "expected an integer");
  if (i->get() < lo || i->get() > hi) {
    throw Error(key, "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                         std::to_string(i->get()));
  }
  return i->get();
}

std::vector<double> TomlTable::NumberList(const std::string& key, double lo, double hi,
                                          const std::string& what) const {
  const toml::node* node = Get(key);
  if (node == nullptr) throw Error(key, "expected this key (a list of " + what + ")");
  const toml::array* a = node->as_array();
  if (a == nullptr || a->empty()) throw Error(key, "expected a non-empty list of " + what);
  std::vector<double> out;
  for (const toml::node& e : *a) {
    std::string text;
    const std::optional<double> v = TomlNumber(e, text);
    if (!v) throw InputError(At(file_, e.source(), prefix_ + key), "expected numbers (" + what + ")");
    if (!std::isfinite(*v) || *v < lo || *v > hi) {
      throw InputError(At(file_, e.source(), prefix_ + key), OutOfRangeProblem(what, lo, hi, text));
    }
    out.push_back(*v);
  }
  return out;
}

std::vector<std::string> TomlTable::StringList(const std::string& key) const {
  const toml::node* node = Get(key);
  if (node == nullptr) throw Error(key, "expected this key (a list of strings)");
  const toml::array* a = node->as_array();
  if (a == nullptr || a->empty()) throw Error(key, "expected a non-empty list of strings");
  std::vector<std::string> out;
  for (const toml::node& e : *a) {
    const auto v = e.value<std::string>();
    if (!v || v->empty()) throw InputError(At(file_, e.source(), prefix_ + key), "expected non-empty strings");
    out.push_back(*v);
  }
  return out;
}

TomlTable TomlTable::Table(const std::string& key, std::initializer_list<const char*> allowed) const {
  const toml::node* node = Get(key);
  if (node == nullptr || !node->is_table()) throw Error(key, "expected a [" + prefix_ + key + "] table");
  return TomlTable(*node->as_table(), file_, prefix_ + key + ".", allowed);
}

std::vector<const toml::table*> TomlTable::Tables(const std::string& key, bool required) const {
  const toml::node* node = Get(key);
  if (node == nullptr) {
    if (required) throw Error(key, "expected at least one [[" + prefix_ + key + "]] table");
    return {};
  }
  if (!node->is_array_of_tables()) throw Error(key, "expected [[" + prefix_ + key + "]] tables");
  std::vector<const toml::table*> out;
  for (const toml::node& e : *node->as_array()) out.push_back(e.as_table());
  return out;
}

}  // namespace trackride
