configure_file(version.h.in ${CMAKE_CURRENT_BINARY_DIR}/include/core/version.h @ONLY)

# core/ holds the shared types, units, errors and artefact I/O of every stage.
file(GLOB TRACKRIDE_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(trackride_core ${TRACKRIDE_CORE_SOURCES})
target_include_directories(trackride_core PUBLIC ${PROJECT_SOURCE_DIR}
                                                 ${CMAKE_CURRENT_BINARY_DIR}/include)
target_link_libraries(trackride_core PUBLIC nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus
                                     PRIVATE OpenSSL::Crypto PkgConfig::FFTW3)
trackride_target_defaults(trackride_core)
# A build that is not installed finds the shipped data in its source tree (core/data_dir.h);
# an installed one finds it relative to the executable.
set_source_files_properties(data_dir.cc PROPERTIES COMPILE_DEFINITIONS
  TRACKRIDE_SOURCE_TREE="${PROJECT_SOURCE_DIR}")
