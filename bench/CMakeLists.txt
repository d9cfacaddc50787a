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
