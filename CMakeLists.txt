cmake_minimum_required(VERSION 3.25)
project(freehoi VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

# FREEHOI_SANITIZE: "" (none), "address" (ASan + UBSan) or "thread" (TSan).
set(FREEHOI_SANITIZE "" CACHE STRING "sanitizer build: address or thread")
option(FREEHOI_BUILD_BENCH "build the benchmarks" ON)
option(FREEHOI_BUILD_TESTS "build the tests" ON)

find_program(CCACHE ccache)
if(CCACHE)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE})
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE})
endif()

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
if(FREEHOI_SANITIZE STREQUAL "address")
  # vptr is off: oneTBB 2021.8 flow-graph tasks trip its downcast check although they are
  # valid objects (the allocator constructs them in place), so every graph run would abort.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=vptr -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined -fno-sanitize=vptr)
elseif(FREEHOI_SANITIZE STREQUAL "thread")
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(ZLIB REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(assimp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nanoflann REQUIRED)
find_package(Ceres REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d features2d videoio)

# Core: the ECS, the store and the component catalog (everything else builds on it).
add_library(freehoi_core
  engine/field.cpp engine/schema.cpp engine/registry.cpp engine/scheduler.cpp
  engine/cancellation.cpp engine/progress.cpp engine/query.cpp
  engine/store/hdf5.cpp engine/store/chunk_codec.cpp engine/store/dataset_writer.cpp
  engine/store/shard_buffer.cpp engine/store/shard_file.cpp engine/store/store_writer.cpp
  engine/store/store_reader.cpp engine/store/chunk_reader.cpp
  components/catalog.cpp components/entity_json.cpp)
target_include_directories(freehoi_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${HDF5_INCLUDE_DIRS})
target_link_libraries(freehoi_core PUBLIC Eigen3::Eigen TBB::tbb ${HDF5_C_LIBRARIES}
  PRIVATE ZLIB::ZLIB nlohmann_json::nlohmann_json)

# Systems and graphs of the pipeline stages.
add_library(freehoi_systems
  systems/mesh/mesh_file.cpp systems/mesh/import_mesh.cpp systems/mesh/sample_points.cpp
  systems/mesh/export_mesh.cpp systems/mesh/seal.cpp
  systems/contact/contact_map.cpp
  systems/eval/solid_grid.cpp systems/eval/metrics.cpp systems/eval/diversity.cpp
  systems/eval/point_features.cpp systems/eval/sample_metrics.cpp
  systems/hand/hand_model.cpp systems/hand/webxr_hand.cpp systems/hand/hand_model_file.cpp
  systems/hand/hand_jacobian.cpp systems/hand/hand_parts.cpp systems/hand/pose_hand_system.cpp
  systems/hand/scripted_placement.cpp systems/contact/part_contacts.cpp
  systems/physics/mesh_distance.cpp systems/physics/hand_physics.cpp systems/physics/losses.cpp
  systems/physics/refinement_loss.cpp
  systems/video/annotations.cpp systems/video/clip_filter.cpp systems/video/masks.cpp
  systems/video/o2hoi_pairing.cpp systems/video/something_else_index.cpp systems/video/json_entries.cpp
  systems/video/video_reader.cpp
  systems/synth/synthetic_clip.cpp
  systems/render/camera.cpp systems/render/rasterizer.cpp systems/render/previews.cpp
  graphs/import_meshes.cpp graphs/evaluate.cpp graphs/hoi_demo.cpp graphs/construct.cpp)
target_link_libraries(freehoi_systems PUBLIC freehoi_core ${OpenCV_LIBS} PRIVATE assimp::assimp
  nlohmann_json::nlohmann_json nanoflann::nanoflann Ceres::ceres)
target_include_directories(freehoi_systems PUBLIC ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(freehoi_systems PRIVATE FREEHOI_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/data/open")

add_executable(freehoi cli/freehoi.cpp)
target_link_libraries(freehoi PRIVATE freehoi_systems CLI11::CLI11 nlohmann_json::nlohmann_json)

if(FREEHOI_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FREEHOI_BUILD_BENCH)
  add_subdirectory(bench)
endif()
