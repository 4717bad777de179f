configure_file(version.h.in ${CMAKE_CURRENT_BINARY_DIR}/include/core/version.h @ONLY)

# core/ holds the shared types, units, errors and artefact I/O of every stage.
file(GLOB TRACKRIDE_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(trackride_core ${TRACKRIDE_CORE_SOURCES})
target_include_directories(trackride_core PUBLIC ${PROJECT_SOURCE_DIR}
                                                 ${CMAKE_CURRENT_BINARY_DIR}/include)
target_link_libraries(trackride_core PUBLIC nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus
                                     PRIVATE OpenSSL::Crypto PkgConfig::FFTW3 PkgConfig::HDF5)
trackride_target_defaults(trackride_core)
trackride_unity_build(trackride_core)
trackride_sanitizer_o0(trackride_core HOT csv.cc)
