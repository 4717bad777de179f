# Tests of fit: the estimator's statistics on synthetic records, the broken law, options,
# the reference data, fits.json and the command's exit codes (cmd_fit_test runs the built
# trackride executable: build the trackride target first). synth_crosscheck_test checks the
# statistics on the synthesis stage's generator too.
trackride_add_test_binary(fit_tests fit_test.cc references_test.cc roughness_io_test.cc
                          cmd_fit_test.cc synth_crosscheck_test.cc verdict_test.cc stage_test.cc
                          reference_files_test.cc)
target_link_libraries(fit_tests PRIVATE trackride_fit trackride_synth trackride_core Boost::boost)
