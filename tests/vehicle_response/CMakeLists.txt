# Tests of vehicle_response: closed forms, the thesis's tables, consistency checks, and the
# commands' exit codes. One binary.
trackride_add_test_binary(vehicle_response_tests
  model_test.cc
  response_test.cc
  wheelset_test.cc
  inertance_test.cc
  unit_train_lateral_test.cc
  command_test.cc)
target_link_libraries(vehicle_response_tests PRIVATE trackride_vehicle_response)
