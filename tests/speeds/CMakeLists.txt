# Tests of the speeds stage: the thesis's criteria figures, the search against closed forms and
# synthetic models with known answers, the kinematic scans, and the command's exit codes.
trackride_add_test_binary(speeds_tests
  criteria_test.cc
  search_test.cc
  kinematic_test.cc
  classes_test.cc
  model_store_test.cc
  command_test.cc
  search_option_errors_test.cc)
target_link_libraries(speeds_tests PRIVATE trackride_speeds trackride_pipeline)
