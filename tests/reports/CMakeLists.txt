# Tests of the report: the page's contents and escaping, and the page in a real browser
# (headless Chromium; skipped, saying so, only where chromium is not installed).
# The processed surveys they read are made once per ctest run by the fixture
# reports_processed_surveys; its tests require it, so this binary's discovered tests are added
# here rather than by trackride_add_test_binary (which takes no fixture).
set(processed ${CMAKE_CURRENT_BINARY_DIR}/processed)
set(artefacts ${CMAKE_CURRENT_BINARY_DIR}/artefacts)  # the browser's screenshot, PDF and first page

add_library(reports_test_surveys STATIC processed_surveys.cc)
target_compile_definitions(reports_test_surveys PUBLIC
  TRACKRIDE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  TRACKRIDE_BINARY="$<TARGET_FILE:trackride>"
  TRACKRIDE_REPORTS_FIXTURE="${processed}"
  TRACKRIDE_REPORTS_ARTEFACTS="${artefacts}")
target_include_directories(reports_test_surveys PUBLIC ${PROJECT_SOURCE_DIR})
trackride_target_defaults(reports_test_surveys)
add_dependencies(reports_test_surveys trackride)

add_executable(make_processed_surveys make_processed_surveys.cc)
target_link_libraries(make_processed_surveys PRIVATE reports_test_surveys)
trackride_target_defaults(make_processed_surveys)
add_test(NAME reports_processed_surveys COMMAND make_processed_surveys ${processed})
set_tests_properties(reports_processed_surveys PROPERTIES FIXTURES_SETUP reports_processed_surveys
                                                          LABELS reports_tests)

add_executable(reports_tests html_test.cc report_test.cc browser_test.cc)
target_link_libraries(reports_tests PRIVATE trackride_reports reports_test_surveys GTest::gtest_main GTest::gmock)
trackride_target_defaults(reports_tests)
gtest_discover_tests(reports_tests DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS reports_tests FIXTURES_REQUIRED reports_processed_surveys)
