# Tests of trackride run: an archive processed incrementally into per-road tables, a failing run
# isolated, kills and concurrent runs, shards merged, and road trends against a known rate.
trackride_add_test_binary(run_tests run_test.cc trend_test.cc)
target_link_libraries(run_tests PRIVATE trackride_pipeline)
