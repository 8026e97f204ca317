# bench/: benchmarks (Google Benchmark) and the scripts that compare against peers. Speed goals are
# met here, never in timed unit tests.
find_package(benchmark REQUIRED)

# The conduction problem's solve time and accuracy per case, order and tolerance.
add_executable(bench_bvp bvp_benchmark.cpp)
target_link_libraries(bench_bvp PRIVATE knudsen::conduction benchmark::benchmark fmt::fmt
                                        knudsen_warnings)

# The same problem's right-hand side and Jacobian behind a C interface, so that scipy's solve_bvp
# (bench/compare_scipy.py) solves exactly the equations knudsen solves, with the same closures.
add_library(knudsen_conduction_capi SHARED conduction_capi.cpp)
target_link_libraries(knudsen_conduction_capi PRIVATE knudsen::conduction knudsen_warnings)
