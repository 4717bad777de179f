# Benchmark response: the factored A(omega) reused across speeds against the full solve per
# frequency and speed, 8-DOF gondola car, 2000 frequencies x 200 speeds. See README.md.
add_executable(response_bench response_bench.cc)
target_link_libraries(response_bench PRIVATE trackride_vehicle_response benchmark::benchmark)
trackride_target_defaults(response_bench)
