# fit/: the roughness fit (A, n, break frequency) of track spectra and the reference tracks.
add_library(trackride_fit fit.cc quality.cc references.cc stage.cc)
target_link_libraries(trackride_fit PUBLIC trackride_core
                                    PRIVATE Boost::boost tomlplusplus::tomlplusplus)
trackride_target_defaults(trackride_fit)
trackride_unity_build(trackride_fit)
