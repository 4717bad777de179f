trackride_add_test_binary(core_tests artefact_test.cc csv_test.cc enum_names_test.cc fft_test.cc hdf5_table_test.cc output_folder_test.cc
                          units_test.cc physical_ranges_test.cc option_names_test.cc
                          channel_block_test.cc channel_ranges_test.cc)
# HDF5 itself, for the tests that forge files trackride would not write.
target_link_libraries(core_tests PRIVATE trackride_core PkgConfig::HDF5)
target_sources(core_tests PRIVATE survey_manifest_test.cc)
target_sources(core_tests PRIVATE window_test.cc toml_reader_test.cc)
