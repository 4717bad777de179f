# trackride_spectral: one-sided PSD estimation (periodogram, Welch) of uniform channels.
add_library(trackride_spectral welch.cc psd.cc)
target_link_libraries(trackride_spectral PUBLIC trackride_core PRIVATE Boost::headers)
trackride_target_defaults(trackride_spectral)
trackride_unity_build(trackride_spectral)
