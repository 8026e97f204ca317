# bench/: benchmarks (Google Benchmark) and the scripts that compare against peers. Speed goals are
# met here, never in timed unit tests.

find_package(GSL 2 REQUIRED)  # md_error_calibration: batch means (gsl_stats_sd)

# The md engine's speed on the paper's systems (docs/md.md): a dedicated timing binary with its
# own medians, since one measurement is seconds of simulation.
add_executable(knudsen_md_speed md_speed.cpp)
target_link_libraries(knudsen_md_speed PRIVATE knudsen::md fmt::fmt knudsen_warnings)
# An experiment on the engine's design (docs/md.md, "Tube registration"): a minimal elastic
# periodic box with tube registration instead of cell-crossing events, to compare with the engine.
add_executable(md_tube_experiment md_tube_experiment.cpp)
target_link_libraries(md_tube_experiment PRIVATE knudsen_warnings)
# It checks itself (exit code): energy to 1e-9, no pair closer than 1 − 1e-9 d, and the collision
# rate within 2% of Enskog's with Carnahan–Starling g0, which is within 0.3% of the true rate at
# these densities; 10⁵ collisions give about 0.5% statistical error. The second case starts with
# every centre exactly on cell faces (L = 25: lattice spacing twice the cell width), where a tube
# that ended at once would stall the run.
add_test(NAME md_tube_experiment_dense COMMAND md_tube_experiment 20 0.15 100000 1 2)
add_test(NAME md_tube_experiment_on_faces COMMAND md_tube_experiment 25 0.05 100000 1 2)
set_tests_properties(md_tube_experiment_dense md_tube_experiment_on_faces PROPERTIES TIMEOUT 60)
find_package(benchmark REQUIRED)

# The conduction problem's solve time and accuracy per case, order and tolerance.
add_executable(bench_bvp bvp_benchmark.cpp)
target_link_libraries(bench_bvp PRIVATE knudsen::conduction benchmark::benchmark fmt::fmt
                                        knudsen_warnings)

# The same problem's right-hand side and Jacobian behind a C interface, so that scipy's solve_bvp
# (bench/compare_scipy.py) solves exactly the equations knudsen solves, with the same closures.
add_library(knudsen_conduction_capi SHARED conduction_capi.cpp)
target_link_libraries(knudsen_conduction_capi PRIVATE knudsen::conduction knudsen_warnings)

# One conduction solve repeated, for callgrind profiles of where a small solve's time goes.
add_executable(bvp_repeat bvp_repeat.cpp)
target_link_libraries(bvp_repeat PRIVATE knudsen::conduction knudsen_warnings)

# The core's clock rate (a chain of dependent adds), to turn timings into cycles in docs/md.md.
add_executable(clock_rate clock_rate.cpp)
target_link_libraries(clock_rate PRIVATE knudsen_warnings)

# A sweep's and a map's cost per point against a warm single solve (docs/library.md, Speed).
add_executable(bvp_sweep bvp_sweep.cpp)
target_link_libraries(bvp_sweep PRIVATE knudsen::conduction knudsen_warnings)

# The MD's reported standard errors for runs of several lengths cut from long run files, against
# independent seeds (bench/calibrate_errors.py; docs/accuracy-vs-time.md, section 3).
add_executable(md_error_calibration md_error_calibration.cpp)
target_link_libraries(md_error_calibration PRIVATE knudsen::md nlohmann_json::nlohmann_json GSL::gsl
                                                   knudsen_warnings)
