# Tests of synth: the generator's spectra against closed forms, the writer, the spec reader,
# the command and the committed samples (which need the trackride executable).
trackride_add_test_binary(synth_tests irregularity_test.cc survey_test.cc)
target_link_libraries(synth_tests PRIVATE trackride_synth trackride_core tomlplusplus::tomlplusplus)
add_dependencies(synth_tests trackride)
# Defines a name that another file of this binary defines too: compiled on its own.
set_source_files_properties(survey_test.cc PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
