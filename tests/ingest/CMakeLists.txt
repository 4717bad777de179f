trackride_add_test_binary(ingest_tests resample_test.cc ingest_test.cc errors_test.cc samples_test.cc
                          resample_method_test.cc)
target_link_libraries(ingest_tests PRIVATE trackride_ingest)
