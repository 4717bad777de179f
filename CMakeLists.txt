cmake_minimum_required(VERSION 3.25)
project(trackride VERSION 0.1.0 DESCRIPTION "Permissible speeds for mine railways from track surveys"
        LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(TRACKRIDE_BUILD_TESTS "Build the GoogleTest suites (ctest)" ON)
option(TRACKRIDE_BUILD_BENCH "Build the benchmarks in bench/" OFF)
option(TRACKRIDE_SANITIZE "Instrument with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(TRACKRIDE_WERROR "Treat compiler warnings as errors" OFF)

include(cmake/TrackrideDefaults.cmake)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
find_package(tomlplusplus 3 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(OpenSSL REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
find_package(Threads REQUIRED)

# Stage libraries stand on core/ and never include one another; only app/ composes them.
add_subdirectory(core)
add_subdirectory(ingest)
add_subdirectory(synth)
add_subdirectory(spectral)
add_subdirectory(inversion)
add_subdirectory(fit)
add_subdirectory(vehicle_response)
add_subdirectory(app)

if(TRACKRIDE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()

if(TRACKRIDE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
