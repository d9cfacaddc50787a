# The libFuzzer targets (FREEHOI_FUZZ=ON, clang; run by scripts/fuzz). Each target is one
# tests/fuzz/fuzz_<name>.cpp defining LLVMFuzzerTestOneInput; its seed corpus is
# tests/fuzz/corpus/<name>, and the crashes found are kept in tests/fuzz/regressions/<name>
# (replayed by every ordinary build's CTests: tests/CMakeLists.txt).
find_package(assimp REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core)

# Only the readers fuzzed, and what they need, instrumented like the engine.
add_library(freehoi_fuzz_readers STATIC
  ${PROJECT_SOURCE_DIR}/components/catalog.cpp
  ${PROJECT_SOURCE_DIR}/systems/video/annotations.cpp
  ${PROJECT_SOURCE_DIR}/systems/video/json_entries.cpp
  ${PROJECT_SOURCE_DIR}/systems/recon/hand_files.cpp
  ${PROJECT_SOURCE_DIR}/systems/caption/dsc.cpp
  ${PROJECT_SOURCE_DIR}/systems/hand/hand_parts.cpp ${PROJECT_SOURCE_DIR}/systems/hand/hand_model.cpp
  ${PROJECT_SOURCE_DIR}/systems/hand/hand_model_file.cpp ${PROJECT_SOURCE_DIR}/systems/hand/webxr_hand.cpp
  ${PROJECT_SOURCE_DIR}/systems/data/data_dir.cpp
  ${PROJECT_SOURCE_DIR}/systems/mesh/mesh_file.cpp ${PROJECT_SOURCE_DIR}/systems/mesh/vertex_normals.cpp
  fuzz_input_file.cpp)
target_include_directories(freehoi_fuzz_readers PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(freehoi_fuzz_readers PUBLIC freehoi_core assimp::assimp ${OpenCV_LIBS})

foreach(name query annotations hand_files dsc mesh_import shard_reader)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE freehoi_fuzz_readers)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
target_compile_definitions(freehoi_fuzz_readers PRIVATE FREEHOI_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
