# One GoogleTest binary per stage, discovered by CTest. Test data written by tests goes to
# the build tree; inputs the tests read live beside them or in samples/.
# The tests' scratch folders (std::filesystem::temp_directory_path) are this build's own, so two
# builds' suites can run at once without sharing a folder.
set(TRACKRIDE_TEST_TMPDIR ${CMAKE_CURRENT_BINARY_DIR}/tmp)
file(MAKE_DIRECTORY ${TRACKRIDE_TEST_TMPDIR})
function(trackride_add_test_binary name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest_main GTest::gmock)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})  # tests/common/
  target_compile_definitions(${name} PRIVATE
    TRACKRIDE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    TRACKRIDE_BINARY="$<TARGET_FILE:trackride>")
  add_dependencies(${name} trackride)  # tests run the command line too
  trackride_target_defaults(${name})
  # The tests' own code (fixtures, expectations, file handling) is compiled at -O0: it builds
  # fastest (clang's -O1 with the sanitizers takes twice as long), and a test's time goes to the
  # code under test, which keeps the build's flags. On x86-64 (SSE2, no contraction) the
  # floating-point results are the same at every level.
  target_compile_options(${name} PRIVATE -O0)
  # A binary's test files are compiled together (a unity build, in batches of 8), so that the
  # headers they share are parsed once: it halves their build with gcc. So the names a test
  # file defines must differ from those of the other files of its binary; what several share
  # goes into the binary's test_util.h.
  set_target_properties(${name} PROPERTIES UNITY_BUILD ON)
  # With clang, the headers nearly every test includes are parsed once for all the test
  # binaries (they share their compile options): at -O0 that takes about a third off the test
  # files' build. gcc gained nothing from it.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    if(name STREQUAL core_tests)
      target_precompile_headers(${name} PRIVATE <algorithm> <cmath> <filesystem> <fstream> <map> <optional>
                                <sstream> <string> <vector> <nlohmann/json.hpp> <gtest/gtest.h> <gmock/gmock.h>)
    else()
      target_precompile_headers(${name} REUSE_FROM core_tests)
    endif()
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${name} ENVIRONMENT TMPDIR=${TRACKRIDE_TEST_TMPDIR})
endfunction()

add_subdirectory(core)
add_subdirectory(ingest)
add_subdirectory(synth)
add_subdirectory(spectral)
add_subdirectory(inversion)
add_subdirectory(fit)
add_subdirectory(vehicle_response)
add_subdirectory(speeds)
add_subdirectory(folders)
add_subdirectory(input)
add_subdirectory(process)
add_subdirectory(sections)
add_subdirectory(reports)
add_subdirectory(cli)
add_subdirectory(run)

# Another tool reads the HDF5 data files: Debian's python3 with h5py (scripts/install-deps.sh).
add_test(NAME Formats.H5pyReadsEachHdf5DataFileAsItsCsvForm
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/formats/hdf5_interop_test.py $<TARGET_FILE:trackride>
                 ${PROJECT_SOURCE_DIR}/samples/ellington-main-arterial ${CMAKE_CURRENT_BINARY_DIR}/formats-interop)
set_tests_properties(Formats.H5pyReadsEachHdf5DataFileAsItsCsvForm PROPERTIES TIMEOUT 120)

# Every file trackride process writes for each sample, against the hashes in
# process/sample_outputs.sha256 of its form with the numbers rounded (the last bits depend on
# the CPU); TRACKRIDE_EXACT_SAMPLE_OUTPUTS=1 compares the bytes too.
add_test(NAME Samples.ProcessOutputsMatchTheirStoredHashes
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/process/sample_outputs_test.py $<TARGET_FILE:trackride>
                 ${PROJECT_SOURCE_DIR}/samples ${CMAKE_CURRENT_BINARY_DIR}/sample-outputs)
set_tests_properties(Samples.ProcessOutputsMatchTheirStoredHashes PROPERTIES TIMEOUT 60)

# The installed tree, moved, runs the main job; the .deb declares its dependencies.
add_test(NAME Install.MovedTreeRunsTheMainJobAndThePackageDeclaresItsDependencies
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(Install.MovedTreeRunsTheMainJobAndThePackageDeclaresItsDependencies PROPERTIES TIMEOUT 300)
