# Tests of vehicle_response: closed forms, the thesis's tables, consistency checks, and the
# commands' exit codes. One binary.
trackride_add_test_binary(vehicle_response_tests
  model_test.cc
  response_test.cc
  rcond_test.cc
  wheelset_test.cc
  inertance_test.cc
  unit_train_lateral_test.cc
  command_test.cc
  quantity_errors_test.cc
  step_input_errors_test.cc
  names_test.cc)
target_link_libraries(vehicle_response_tests PRIVATE trackride_vehicle_response)
# rcond_test.cc instantiates Eigen's LU, as response.cc does; the linker keeps one copy of
# each, and a copy at the tests' -O0 would slow the library's sweeps in this binary fivefold.
# So it is built as response.cc is.
set_source_files_properties(rcond_test.cc PROPERTIES COMPILE_OPTIONS -O2 SKIP_PRECOMPILE_HEADERS ON)
