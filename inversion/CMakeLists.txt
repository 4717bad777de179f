# trackride_inversion: instrument responses H(Omega) and the inversion S_track = S_m / |H|^2.
add_library(trackride_inversion response.cc invert.cc)
target_link_libraries(trackride_inversion PUBLIC trackride_core)
trackride_target_defaults(trackride_inversion)
trackride_unity_build(trackride_inversion)
