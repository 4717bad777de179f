# Benchmark speeds: the whole speed search of one class with the transfer functions reused across
# speeds against the brute-force search that rebuilds them at every speed. See README.md.
add_executable(speeds_bench speeds_bench.cc)
target_link_libraries(speeds_bench PRIVATE trackride_pipeline)
trackride_target_defaults(speeds_bench)
