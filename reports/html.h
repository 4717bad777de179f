// Text for report.html: escaping for each context text from input files can land in, and
// numbers written for people. Everything a survey or artefact says passes through these.
#pragma once

#include <string>
#include <string_view>

#include "core/artefact.h"

namespace trackride::reports {

// Text as HTML character data or a quoted attribute value: & < > " ' become references, so a
// road named "<script>" is shown, not run.
std::string Esc(std::string_view text);

// JSON for a <script type="application/json"> element: "<", ">", "&" and U+2028/2029 written as
// \u escapes (JSON.parse reads them back), so no string in it can end the element.
std::string JsonForScript(const Json& j);

// Text inside a double-quoted CSS string in a <style> element: every ASCII character other
// than a letter, digit or space as a CSS hex escape; other bytes (UTF-8) as they are.
std::string CssString(std::string_view text);

// A number for people with `significant` digits, "n/a" if not finite: "0.01235", "1.235e-07".
std::string Num(double v, int significant = 4);
// Fixed decimals: Fixed(11.8234, 2) == "11.82".
std::string Fixed(double v, int decimals);
// As HTML, a coefficient in scientific form: "5.97&#8239;×&#8239;10<sup>−8</sup>"; plain for
// numbers between 0.01 and 10000.
std::string SciHtml(double v, int significant = 3);
// The same as plain text with Unicode superscripts, for plots: "5.97×10⁻⁸".
std::string SciText(double v, int significant = 3);
// A unit written in trackride's artefacts ("m^2 (cycles/m)^3", "m/s2", "rad^2/(cycles/m)") as
// HTML with superscripts.
std::string UnitHtml(std::string_view unit);
// The same as plain text with Unicode superscripts, for chart axes (drawn on a canvas).
std::string UnitText(std::string_view unit);

}  // namespace trackride::reports
