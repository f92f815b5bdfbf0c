vdock_add_benchmark(estimator_benchmark SOURCES estimator_benchmark.cc
  DEPS vdock_estimate vdock_test_support)
# Exactness check for renderer speed work (hashes of rendered images; not a benchmark).
vdock_add_benchmark(render_hash SOURCES render_hash.cc DEPS vdock_sim)
# A 101 x 101 fitness map of one rendered pair (vdock fitness-map; issue 20).
vdock_add_benchmark(fitness_map_benchmark SOURCES fitness_map_benchmark.cc
  DEPS vdock_estimate vdock_sim)
# Where the fitness map's peak lies against the truth on rendered pairs (docs/fitness_map.md).
vdock_add_benchmark(fitness_map_peaks SOURCES fitness_map_peaks.cc DEPS vdock_estimate vdock_sim)
