# vehicle_response/: vehicles as data (TOML), eq 2.33 assembly, transfer functions, response
# spectra, band rms, modes, critical speed, flange contact, step response.
# Eigen's decompositions are confined to response.cc (compile time).
add_library(trackride_vehicle_response
  vehicle_toml.cc
  assemble.cc
  spectra.cc
  response.cc
  catalogue.cc
  report.cc
  step_table.cc)
target_link_libraries(trackride_vehicle_response PUBLIC trackride_core Eigen3::Eigen
                                                 PRIVATE tomlplusplus::tomlplusplus)
trackride_target_defaults(trackride_vehicle_response)
trackride_unity_build(trackride_vehicle_response)
# response.cc, which holds the decompositions, compiles alone and beside the batch of the rest.
set_source_files_properties(response.cc PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
# The sanitizer build is at -O1, where clang leaves Eigen's small functions out of line; the
# sweeps here are most of the suite's time under the sanitizers, and -O2 takes a fifth off it.
if(TRACKRIDE_SANITIZE)
  set_source_files_properties(response.cc PROPERTIES COMPILE_OPTIONS -O2)
endif()
