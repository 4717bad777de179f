# libFuzzer harnesses for every reader of user files and artefacts (docs/development.md,
# "Sanitizers and fuzzing"). Built with clang only, with -DTRACKRIDE_BUILD_FUZZ=ON; the whole
# tree is then compiled with coverage for the fuzzer (-fsanitize=fuzzer-no-link, in
# cmake/TrackrideDefaults.cmake). scripts/fuzz.sh runs them on fuzz/corpus/<harness>/.
set(TRACKRIDE_FUZZ_HARNESSES "")
function(trackride_add_fuzzer name)
  add_executable(${name} ${name}.cc)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${name} PRIVATE TRACKRIDE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  trackride_target_defaults(${name})
  set(TRACKRIDE_FUZZ_HARNESSES ${TRACKRIDE_FUZZ_HARNESSES} ${name} PARENT_SCOPE)
endfunction()

trackride_add_fuzzer(fuzz_manifest trackride_ingest)
trackride_add_fuzzer(fuzz_csv trackride_core)
trackride_add_fuzzer(fuzz_channel trackride_core)
trackride_add_fuzzer(fuzz_spectrum trackride_core)
trackride_add_fuzzer(fuzz_fits trackride_core)
trackride_add_fuzzer(fuzz_stage_index trackride_core)
trackride_add_fuzzer(fuzz_vehicle trackride_vehicle_response)
trackride_add_fuzzer(fuzz_class trackride_speeds)
trackride_add_fuzzer(fuzz_criteria trackride_speeds)
add_custom_target(fuzzers DEPENDS ${TRACKRIDE_FUZZ_HARNESSES})
