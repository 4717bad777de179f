#include "core/error.h"

namespace trackride {

std::string FormatLocation(const InputLocation& where) {
  std::string out;
  if (!where.file.empty()) {
    out += where.file;
    if (where.line > 0) {
      out += ':' + std::to_string(where.line);
      if (where.column > 0) out += ':' + std::to_string(where.column);
    }
    out += ": ";
  }
  if (!where.field.empty()) out += where.field + ": ";
  return out;
}

InputError::InputError(InputLocation where, const std::string& problem)
    : std::runtime_error(FormatLocation(where) + problem),
      where_(std::move(where)),
      problem_(problem) {}

InputError OptionError(const std::string& option, const std::string& problem) {
  return InputError(InputLocation{.field = option}, problem);
}

}  // namespace trackride
