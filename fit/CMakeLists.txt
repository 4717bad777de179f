# fit/: the roughness fit (A, n, break frequency) of track spectra and the reference tracks.
add_library(trackride_fit fit.cc quality.cc references.cc stage.cc)
target_link_libraries(trackride_fit PUBLIC trackride_core
                                    PRIVATE Boost::boost tomlplusplus::tomlplusplus)
# Where `trackride fit` finds the reference spectra by default (only the files' names and
# hashes are written to artefacts, never this path).
target_compile_definitions(trackride_fit PRIVATE
  TRACKRIDE_REFERENCE_DIR="${PROJECT_SOURCE_DIR}/data/references")
trackride_target_defaults(trackride_fit)
