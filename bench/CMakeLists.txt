# Benchmarks (off by default: -DTRACKRIDE_BUILD_BENCH=ON). Each compares against a reference
# in the same run and prints the ratio; see the README in each folder for how to run it.
find_package(benchmark REQUIRED)
add_subdirectory(csv_read)
add_subdirectory(welch)
add_subdirectory(response)
add_subdirectory(speeds)
