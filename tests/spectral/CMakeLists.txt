# Tests of spectral (and of the spectrum artefact in core, which spectral owns).
trackride_add_test_binary(spectral_tests welch_test.cc spectrum_io_test.cc cli_test.cc)
target_link_libraries(spectral_tests PRIVATE trackride_spectral trackride_core)
