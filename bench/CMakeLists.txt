# bench/: benchmarks (Google Benchmark) and the scripts that compare against peers. Speed goals are
# met here, never in timed unit tests.

# The md engine's speed on the paper's systems (docs/md.md): a dedicated timing binary with its
# own medians, since one measurement is seconds of simulation.
add_executable(knudsen_md_speed md_speed.cpp)
target_link_libraries(knudsen_md_speed PRIVATE knudsen::md fmt::fmt knudsen_warnings)
