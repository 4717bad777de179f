#include "core/enum_names.h"

#include "core/toml_reader.h"

namespace trackride::enum_names_detail {

std::string JoinAlternatives(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : " | ") + n;
  return out;
}

std::string UnknownName(std::string_view what, const std::string& word,
                        const std::vector<std::string>& names) {
  return "unknown " + std::string(what) + " \"" + word + "\"" + DidYouMean(word, names) +
         "; expected " + JoinAlternatives(names);
}

}  // namespace trackride::enum_names_detail
