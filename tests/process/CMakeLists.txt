# Tests of trackride process: every sample end to end, the same bytes as the single commands,
# all or nothing on a failure, options by stage.
trackride_add_test_binary(process_tests process_test.cc)
