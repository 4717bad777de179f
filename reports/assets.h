// What report.html inlines besides its data: Chart.js (Debian's libjs-chart.js, compiled in by
// reports/embed_assets.cmake), the page's own script (reports/report.js) and style sheet
// (reports/report.css). Nothing is read at run time, so a report needs no file beside it.
#pragma once

#include <string_view>

namespace trackride::reports::assets {

std::string_view ChartJs();         // the UMD build, chart.min.js, as shipped
std::string_view ChartJsVersion();  // "3.9.1"
std::string_view ChartJsSha256();   // of the bytes above, lower-case hex
std::string_view ReportScript();    // reports/report.js
std::string_view ReportStyle();     // reports/report.css

}  // namespace trackride::reports::assets
