# Welch PSD of a 1e7-sample record against scipy.signal.welch (README.md: run_bench.py).
add_executable(welch_bench welch_bench.cc)
target_link_libraries(welch_bench PRIVATE trackride_spectral)
trackride_target_defaults(welch_bench)
