# reports/: report.html, the self-contained page of a processed survey (docs/report.md).
# Chart.js comes from Debian's libjs-chart.js and is compiled into the library with the page's
# own script and style sheet, so a report needs no network and no file beside it.
find_file(TRACKRIDE_CHARTJS chart.min.js PATHS /usr/share/javascript/chart.js NO_DEFAULT_PATH
          DOC "Chart.js 3 or later, UMD build, inlined into report.html (Debian: libjs-chart.js)")
if(NOT TRACKRIDE_CHARTJS)
  message(FATAL_ERROR "reports/: Chart.js not found at /usr/share/javascript/chart.js/chart.min.js: install "
                      "Debian's libjs-chart.js (scripts/install-deps.sh), or give -DTRACKRIDE_CHARTJS=FILE")
endif()

set(assets_cc ${CMAKE_CURRENT_BINARY_DIR}/assets.cc)
add_custom_command(
  OUTPUT ${assets_cc}
  COMMAND ${CMAKE_COMMAND} -DOUT=${assets_cc} -DCHARTJS=${TRACKRIDE_CHARTJS}
          -DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/report.js -DSTYLE=${CMAKE_CURRENT_SOURCE_DIR}/report.css
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  DEPENDS embed_assets.cmake report.js report.css ${TRACKRIDE_CHARTJS}
  COMMENT "Inlining Chart.js and the report's script and style sheet"
  VERBATIM)

add_library(trackride_reports html_report.cc report_plots.cc survey_folders.cc reference_curves.cc html.cc roads_html.cc ${assets_cc})
target_link_libraries(trackride_reports PUBLIC trackride_core)
trackride_target_defaults(trackride_reports)
trackride_unity_build(trackride_reports)
# The inlined assets (about 1 MB of bytes) compile alone, so that a change to the page's script
# or style sheet does not recompile the library's sources.
set_source_files_properties(${assets_cc} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
trackride_sanitizer_o0(trackride_reports)
