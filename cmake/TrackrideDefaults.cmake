# Compiler settings shared by every trackride target.

if(TRACKRIDE_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "TRACKRIDE_BUILD_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # Coverage for libFuzzer in every library; the harnesses link the fuzzer's main. The fuzzer
  # runs under the sanitizers, so they come with it.
  set(TRACKRIDE_SANITIZE ON)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

if(TRACKRIDE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# trackride_target_defaults(<target>): warnings (clean at -Wall -Wextra) for project code only,
# so third-party headers do not decide whether the build is clean.
function(trackride_target_defaults target)
  # GCC 12 flags designated initialisers that leave members at their defaults
  # (InputLocation{.file = f}); that is the intended use, so that one warning is off.
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow
                                           -Wno-missing-field-initializers)
  if(TRACKRIDE_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# trackride_unity_build(<target>): the target's sources compiled in batches of 8 (CMake's unity
# build), with TRACKRIDE_UNITY_BUILD (on by default). Each file's own code is small beside the
# headers it parses (nlohmann/json, Eigen, the standard library: 4 to 6 s of a 9 s compile with
# gcc), so a batch parses them once. Names at namespace scope in the .cc files of one target
# must therefore differ between files, anonymous namespaces included: a clash is mostly a
# compile error, but two helpers of one name with different parameters would silently become
# one overload set. Sources with their own COMPILE_OPTIONS (trackride_sanitizer_o0's HOT files,
# vehicle_response/response.cc in the sanitizer build) are compiled alone.
function(trackride_unity_build target)
  if(TRACKRIDE_UNITY_BUILD)
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
  endif()
endfunction()

# trackride_sanitizer_o0(<target> [HOT <source>...]): in the sanitizer build, <target> is
# compiled at -O0, except the HOT sources, which keep the build's level. That build is there
# to find memory errors and undefined behaviour, which the sanitizers find at -O0 as well; for
# code where little of the suite's time goes (files, messages, options, reports) clang's -O1
# with the sanitizers takes twice as long to build as -O0 and gains the suite little. The HOT
# sources are those whose loops a test's time goes to.
function(trackride_sanitizer_o0 target)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "HOT")
  if(TRACKRIDE_SANITIZE)
    target_compile_options(${target} PRIVATE -O0)
    if(arg_HOT)
      set_source_files_properties(${arg_HOT} PROPERTIES COMPILE_OPTIONS -O1)
    endif()
  endif()
endfunction()
