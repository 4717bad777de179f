# synth/: the seeded generator of survey runs with a known track spectrum (docs/synth.md).
add_library(trackride_synth irregularity.cc spec.cc survey_writer.cc)
target_link_libraries(trackride_synth PUBLIC trackride_core PRIVATE tomlplusplus::tomlplusplus)
trackride_target_defaults(trackride_synth)
trackride_unity_build(trackride_synth)
