# Tests of synth: the generator's spectra against closed forms, the writer, the spec reader,
# the command and the committed samples (which need the trackride executable).
trackride_add_test_binary(synth_tests irregularity_test.cc survey_test.cc ranges_test.cc)
target_link_libraries(synth_tests PRIVATE trackride_synth trackride_core tomlplusplus::tomlplusplus)
add_dependencies(synth_tests trackride)
target_sources(synth_tests PRIVATE manifest_test.cc)
