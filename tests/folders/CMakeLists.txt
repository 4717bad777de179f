# Output folders as a hostile tester meets them (the built executable): kills at seeded moments,
# two writers, a full disk, --out overlapping an input, artefacts naming files outside their folder.
trackride_add_test_binary(folders_tests kill_test.cc writers_test.cc inputs_test.cc)
target_link_libraries(folders_tests PRIVATE trackride_core)
