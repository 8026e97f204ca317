# bench/: benchmarks (Google Benchmark) and the scripts that compare against peers. Speed goals are
# met here, never in timed unit tests.
