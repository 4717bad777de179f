configure_file(version.h.in ${CMAKE_CURRENT_BINARY_DIR}/include/core/version.h @ONLY)

add_library(trackride_core
  artefact.cc
  channel_io.cc
  csv.cc
  error.cc
  fft.cc
  track.cc
  units.cc
)
target_include_directories(trackride_core PUBLIC ${PROJECT_SOURCE_DIR}
                                                 ${CMAKE_CURRENT_BINARY_DIR}/include)
target_link_libraries(trackride_core PUBLIC nlohmann_json::nlohmann_json PRIVATE OpenSSL::Crypto PkgConfig::FFTW3)
trackride_target_defaults(trackride_core)
