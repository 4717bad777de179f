# Tests of inversion: synthetic tracks (synth) through each instrument, estimated by
# spectral, inverted by inversion; fit_chain_test runs whole survey runs through ingest and
# fit too (tests/inversion/fit_chain.h).
trackride_add_test_binary(inversion_tests inversion_test.cc chart_resampling_test.cc fit_chain_test.cc)
target_link_libraries(inversion_tests PRIVATE trackride_inversion trackride_spectral trackride_synth
                                              trackride_ingest trackride_fit trackride_core)
