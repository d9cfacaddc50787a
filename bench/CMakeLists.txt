find_package(benchmark REQUIRED)

# Store figures (ingest, random read, query, streaming memory) as one bench command whose
# numbers bench/run puts beside the h5py and write()+fsync baselines.
add_executable(freehoi_store_bench store_bench.cpp synthetic.cpp)
target_link_libraries(freehoi_store_bench PRIVATE freehoi_systems nlohmann_json::nlohmann_json)

# Scheduler overhead and scaling (Google Benchmark).
add_executable(freehoi_scheduler_bench scheduler_bench.cpp synthetic.cpp)
target_link_libraries(freehoi_scheduler_bench PRIVATE freehoi_systems benchmark::benchmark)

# Contact maps (contacts issue): per sample against numpy/scipy, and 1 -> 2 thread scaling.
add_executable(freehoi_contact_bench contact_bench.cpp)
target_link_libraries(freehoi_contact_bench PRIVATE freehoi_systems)

# Video front end (video issue): decode/masks/matching split, pairing throughput, memory.
add_executable(freehoi_video_bench video_bench.cpp)
target_link_libraries(freehoi_video_bench PRIVATE freehoi_systems nlohmann_json::nlohmann_json)

# The task graph (engine issue): two independent CPU-bound systems, 1 -> 2 threads, beside the
# same systems chained.
add_executable(freehoi_dag_bench dag_bench.cpp)
target_link_libraries(freehoi_dag_bench PRIVATE freehoi_core)

# Evaluation scaling (engine issue): time per sample of `evaluate` at 200 and 2000 samples.
add_executable(freehoi_eval_bench eval_bench.cpp)
target_link_libraries(freehoi_eval_bench PRIVATE freehoi_systems)

# Reconstruction (reconstruction issue): seconds per sample, 1 -> 2 threads, recovery table.
add_executable(freehoi_recon_bench recon_bench.cpp)
target_link_libraries(freehoi_recon_bench PRIVATE freehoi_systems nlohmann_json::nlohmann_json)

# TOUCH (generation issue): a training step against the same model in Python PyTorch, 1 -> 2
# threads, generation seconds per sample.
add_executable(freehoi_touch_bench touch_bench.cpp)
target_link_libraries(freehoi_touch_bench PRIVATE freehoi_touch freehoi_systems ${TORCH_LIBRARIES}
  nlohmann_json::nlohmann_json)
target_compile_options(freehoi_touch_bench PRIVATE ${TORCH_CXX_FLAGS})
freehoi_use_tcmalloc(freehoi_touch_bench)
target_include_directories(freehoi_touch_bench SYSTEM PRIVATE ${TORCH_INCLUDE_DIRS})
# The Python step runs on the allocator the C++ one has (LD_PRELOAD), so the two compare code.
# FREEHOI_BENCH_DIR: where bench/python/touch_step.py is (the one bench unit with a source path
# in its flags, so the one that misses the compiler cache in a second clone).
target_compile_definitions(freehoi_touch_bench PRIVATE FREEHOI_BENCH_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  FREEHOI_PRELOAD="${FREEHOI_TCMALLOC}")

# Test-time adaptation alone (generation issue): seconds per sample for 500 iterations and the
# time of each loss term.
add_executable(freehoi_tta_bench tta_bench.cpp)
target_link_libraries(freehoi_tta_bench PRIVATE freehoi_systems)
