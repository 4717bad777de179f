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

std::string EscapeControl(std::string_view text) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  out.reserve(text.size());
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (c >= 0x20 && c != 0x7f) {
      out += ch;
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else {
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 15];
    }
  }
  return out;
}

bool HasControl(std::string_view text) {
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (c < 0x20 || c == 0x7f) return true;
  }
  return false;
}

InputError::InputError(InputLocation where, const std::string& problem)
    : std::runtime_error(EscapeControl(FormatLocation(where) + problem)),
      where_(std::move(where)),
      problem_(problem) {}

InputError OptionError(const std::string& option, const std::string& problem) {
  return InputError(InputLocation{.field = option}, problem);
}

InputError ValueError(const std::string& quantity, const std::string& problem) {
  return InputError(InputLocation{.field = quantity, .quantity = true}, problem);
}

InputError NamedByOption(const InputError& e, const OptionNames& names) {
  const InputLocation& at = e.where();
  if (!at.quantity && !at.file.empty()) return e;
  for (const OptionName& n : names) {
    if (n.quantity != at.field) continue;
    InputLocation where = at;
    where.field = n.option;
    where.quantity = false;
    return InputError(where, e.problem());
  }
  return e;
}

}  // namespace trackride
