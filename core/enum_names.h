// The names of an enum's values, declared once as a table beside the enum, from which come the
// name of a value, the value of a name, the list for messages and the message for an unknown
// name:
//   enum class Detrend { kNone, kMean, kLinear };
//   inline constexpr auto kDetrendNames = MakeEnumNames<Detrend>(
//       {{Detrend::kNone, "none"}, {Detrend::kMean, "mean"}, {Detrend::kLinear, "linear"}});
//   kDetrendNames.Name(Detrend::kMean)   // "mean"
//   kDetrendNames.Parse("linear")        // Detrend::kLinear (nullopt for an unknown name)
//   kDetrendNames.Alternatives()         // "none | mean | linear"
//   kDetrendNames.Unknown("detrend", w)  // "unknown detrend \"w\"; did you mean ...; expected ..."
// A table must list every enumerator once, in declaration order, each with its own non-empty
// name: a table that does not fails to compile (the enumerators must run 0, 1, 2, ...).
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace trackride {

template <typename E>
struct EnumName {
  E value{};
  std::string_view name;
};

namespace enum_names_detail {

// Whether V is a declared enumerator of its enum. GCC and Clang spell a template argument that
// names one by its name ("[with auto V = ns::E::kX]", "[V = ns::E::kX]") and any other value
// as a number, cast or not ("(ns::E)3"); standard C++20 has no way to ask.
template <auto V>
constexpr bool IsEnumerator() {
  const std::string_view f = __PRETTY_FUNCTION__;
  const std::size_t at = f.find("V = ");
  if (at == std::string_view::npos) return false;
  std::string_view v = f.substr(at + 4);
  v = v.substr(0, v.find_first_of(";]"));
  const std::size_t cast = v.rfind(')');
  if (cast != std::string_view::npos) v.remove_prefix(cast + 1);
  return v.find_first_not_of("-0123456789") != std::string_view::npos;
}

// Not constexpr: a table whose check fails stops the compile at this call.
void TableMustListEachEnumeratorOnceInOrderWithDistinctNames();

std::string JoinAlternatives(const std::vector<std::string>& names);
std::string UnknownName(std::string_view what, const std::string& word,
                        const std::vector<std::string>& names);

}  // namespace enum_names_detail

// Whether `entries` list the enumerators 0 .. N-1 of E in order, E has no enumerator N, and the
// names are non-empty and distinct.
template <typename E, std::size_t N>
constexpr bool ListsEachEnumeratorOnce(const std::array<EnumName<E>, N>& entries) {
  if (enum_names_detail::IsEnumerator<static_cast<E>(N)>()) return false;
  for (std::size_t i = 0; i < N; ++i) {
    if (entries[i].value != static_cast<E>(i) || entries[i].name.empty()) return false;
    for (std::size_t j = 0; j < i; ++j) {
      if (entries[j].name == entries[i].name) return false;
    }
  }
  return true;
}

template <typename E, std::size_t N>
class EnumNames {
 public:
  consteval explicit EnumNames(const std::array<EnumName<E>, N>& entries) : entries_(entries) {
    if (!ListsEachEnumeratorOnce(entries)) {
      enum_names_detail::TableMustListEachEnumeratorOnceInOrderWithDistinctNames();
    }
  }

  // "?" for a value that is no enumerator.
  constexpr std::string_view Name(E value) const {
    const auto i = static_cast<std::size_t>(value);
    return i < N ? entries_[i].name : "?";
  }
  constexpr std::optional<E> Parse(std::string_view name) const {
    for (const EnumName<E>& e : entries_) {
      if (e.name == name) return e.value;
    }
    return std::nullopt;
  }
  // In declaration order, for ClosestWord and DidYouMean (core/toml_reader.h).
  std::vector<std::string> Names() const {
    std::vector<std::string> out;
    for (const EnumName<E>& e : entries_) out.emplace_back(e.name);
    return out;
  }
  // "none | mean | linear", as messages list the choices after "expected ".
  std::string Alternatives() const { return enum_names_detail::JoinAlternatives(Names()); }
  // "unknown <what> \"<word>\"; did you mean \"<name>\"?; expected <Alternatives>", the
  // "did you mean" only for a name close to `word`.
  std::string Unknown(std::string_view what, const std::string& word) const {
    return enum_names_detail::UnknownName(what, word, Names());
  }

  constexpr auto begin() const { return entries_.begin(); }
  constexpr auto end() const { return entries_.end(); }
  static constexpr std::size_t size() { return N; }

 private:
  std::array<EnumName<E>, N> entries_;
};

// The table of E's names; N is the number of entries given.
template <typename E, std::size_t N>
consteval EnumNames<E, N> MakeEnumNames(const EnumName<E> (&entries)[N]) {
  return EnumNames<E, N>(std::to_array(entries));
}

}  // namespace trackride
