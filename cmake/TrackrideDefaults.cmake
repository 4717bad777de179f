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
