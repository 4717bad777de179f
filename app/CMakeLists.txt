# One executable; each subcommand lives in its own cmd_<name>.cc and registers itself, so a
# stage's command can be added without touching the others.
file(GLOB TRACKRIDE_COMMAND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cc)
add_executable(trackride main.cc cli.cc batch.cc stage_options.cc ${TRACKRIDE_COMMAND_SOURCES})
target_link_libraries(trackride PRIVATE trackride_core trackride_ingest trackride_synth
                                        trackride_spectral trackride_inversion trackride_fit
                                        trackride_vehicle_response trackride_speeds trackride_pipeline
                                        trackride_reports
                                        Boost::program_options)
trackride_target_defaults(trackride)
trackride_unity_build(trackride)
trackride_sanitizer_o0(trackride)
