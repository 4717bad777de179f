#include "reports/html.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>

namespace trackride::reports {

std::string Esc(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string JsonForScript(const Json& j) {
  // ensure_ascii writes every non-ASCII character (U+2028 and U+2029 among them) as \u; the
  // three ASCII characters that can start markup occur only inside strings, where \u is valid.
  const std::string text = j.dump(-1, ' ', true);
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    if (c == '<')
      out += "\\u003c";
    else if (c == '>')
      out += "\\u003e";
    else if (c == '&')
      out += "\\u0026";
    else
      out += c;
  }
  return out;
}

std::string CssString(std::string_view text) {
  std::string out;
  for (unsigned char c : text) {
    const bool plain =
        (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == ' ';
    if (plain || c >= 0x80) {
      out += static_cast<char>(c);
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\%x ", c);  // the space ends the escape
      out += buf;
    }
  }
  return out;
}

std::string Num(double v, int significant) {
  if (!std::isfinite(v)) return "n/a";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, significant);
  return std::string(buf, r.ptr);
}

std::string Fixed(double v, int decimals) {
  if (!std::isfinite(v)) return "n/a";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, decimals);
  return std::string(buf, r.ptr);
}

namespace {

// "−8" with a true minus sign.
std::string Exponent(int e) { return (e < 0 ? "\u2212" : "") + std::to_string(std::abs(e)); }

std::string Superscript(std::string_view digits) {
  static constexpr const char* kDigits[] = {"\u2070", "\u00b9", "\u00b2", "\u00b3", "\u2074",
                                            "\u2075", "\u2076", "\u2077", "\u2078", "\u2079"};
  std::string out;
  for (char c : digits) {
    if (c >= '0' && c <= '9')
      out += kDigits[c - '0'];
    else if (c == '-')
      out += "\u207b";
    else if (c == '.')
      out += "\u22c5";
    else
      out += c;
  }
  return out;
}

// Calls emit(base, exponent) for each "base^exponent" in a unit and copies the rest.
template <typename Emit>
std::string ReplacePowers(std::string_view unit, Emit emit) {
  std::string out;
  for (std::size_t i = 0; i < unit.size(); ++i) {
    if (unit[i] == '^') {
      std::size_t j = i + 1;
      while (j < unit.size() && (std::isdigit(static_cast<unsigned char>(unit[j])) ||
                                 unit[j] == '-' || unit[j] == '.'))
        ++j;
      out += emit(unit.substr(i + 1, j - i - 1));
      i = j - 1;
    } else if ((unit[i] == '2' || unit[i] == '4') && i > 0 &&
               std::isalpha(static_cast<unsigned char>(unit[i - 1]))) {
      // "m2", "rad2", "s4": a power written without the caret.
      out += emit(unit.substr(i, 1));
    } else {
      out += unit[i];
    }
  }
  return out;
}

}  // namespace

std::string SciHtml(double v, int significant) {
  if (!std::isfinite(v)) return "n/a";
  if (v == 0 || (std::fabs(v) >= 0.01 && std::fabs(v) < 1e4)) return Num(v, significant);
  int e10 = static_cast<int>(std::floor(std::log10(std::fabs(v))));
  std::string mant = Num(v / std::pow(10.0, e10), significant);
  if (mant == "10" || mant == "-10")
    mant = Num(v / std::pow(10.0, ++e10), significant);  // 9.9996 rounds up
  return mant + "&#8239;\u00d7&#8239;10<sup>" + Exponent(e10) + "</sup>";
}

std::string SciText(double v, int significant) {
  if (!std::isfinite(v)) return "n/a";
  if (v == 0 || (std::fabs(v) >= 0.01 && std::fabs(v) < 1e4)) return Num(v, significant);
  int e10 = static_cast<int>(std::floor(std::log10(std::fabs(v))));
  std::string mant = Num(v / std::pow(10.0, e10), significant);
  if (mant == "10" || mant == "-10") mant = Num(v / std::pow(10.0, ++e10), significant);
  return mant + "\u00d710" + Superscript(std::to_string(e10));
}

std::string UnitHtml(std::string_view unit) {
  return ReplacePowers(Esc(unit),
                       [](std::string_view p) { return "<sup>" + std::string(p) + "</sup>"; });
}

std::string UnitText(std::string_view unit) {
  return ReplacePowers(unit, [](std::string_view p) { return Superscript(p); });
}

}  // namespace trackride::reports
