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
option(TRACKRIDE_UNITY_BUILD "Compile each library's sources in batches (faster from scratch; off for quicker rebuilds of one file)" ON)
option(TRACKRIDE_BUILD_FUZZ "Build the libFuzzer harnesses in fuzz/ (clang only)" OFF)

include(GNUInstallDirs)
include(cmake/TrackrideDefaults.cmake)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
find_package(tomlplusplus 3 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(OpenSSL REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
find_package(Threads REQUIRED)
# The binary hand-off between stages (core/hdf5_table.h): Debian's serial HDF5 C library.
pkg_check_modules(HDF5 REQUIRED IMPORTED_TARGET hdf5>=1.10)

# Stage libraries stand on core/ and never include one another; only pipeline/ and app/ compose them.
add_subdirectory(core)
add_subdirectory(ingest)
add_subdirectory(synth)
add_subdirectory(spectral)
add_subdirectory(inversion)
add_subdirectory(fit)
add_subdirectory(vehicle_response)
add_subdirectory(speeds)
add_subdirectory(reports)
add_subdirectory(pipeline)
add_subdirectory(app)

# The data trackride ships: in an installed tree at <prefix>/share/trackride/<kind>, found from the
# executable's place at run time (core/data_dir.h); the build tree gets the same layout as links
# into the source tree, so a build runs without installing and without a compiled-in path.
set(TRACKRIDE_DATA_KINDS criteria classes references vehicles)
set(TRACKRIDE_DATA_SOURCES ${PROJECT_SOURCE_DIR}/data/criteria ${PROJECT_SOURCE_DIR}/data/classes
                           ${PROJECT_SOURCE_DIR}/data/references ${PROJECT_SOURCE_DIR}/vehicle_response/catalogue)
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/share/trackride)
foreach(kind source IN ZIP_LISTS TRACKRIDE_DATA_KINDS TRACKRIDE_DATA_SOURCES)
  file(CREATE_LINK ${source} ${PROJECT_BINARY_DIR}/share/trackride/${kind} SYMBOLIC)
  install(DIRECTORY ${source}/ DESTINATION ${CMAKE_INSTALL_DATADIR}/trackride/${kind} FILES_MATCHING PATTERN "*.toml")
endforeach()
install(TARGETS trackride RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR} FILES_MATCHING PATTERN "*.md")

# A Debian package (cpack -G DEB in the build folder): the runtime libraries' packages found by
# dpkg-shlibdeps from the executable itself.
set(CPACK_PACKAGE_NAME trackride)
set(CPACK_PACKAGE_VENDOR "trackride")
set(CPACK_PACKAGE_CONTACT "trackride maintainers <trackride@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_GENERATOR DEB)
include(CPack)

if(TRACKRIDE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()

if(TRACKRIDE_BUILD_BENCH)
  add_subdirectory(bench)
endif()

if(TRACKRIDE_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
