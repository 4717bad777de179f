# Every bad input, to the built trackride: exit 2 and one line naming where and what was expected.
trackride_add_test_binary(input_tests input_test.cc)
target_link_libraries(input_tests PRIVATE trackride_core)
