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
# The engine alone (freehoi_core and its tests): oneTBB, HDF5, Eigen and GoogleTest, plus the
# header-only nlohmann-json; no OpenCV, Ceres, assimp or any product code.
option(FREEHOI_CORE_ONLY "build only the engine and its tests" OFF)
# The libFuzzer targets (tests/fuzz), built with clang: the engine and the few readers they
# fuzz, instrumented for coverage with ASan + UBSan; nothing else. scripts/fuzz uses it.
option(FREEHOI_FUZZ "build the libFuzzer targets (needs clang)" OFF)

find_program(CCACHE ccache)
if(CCACHE)
  # Paths relative to the source tree and the build directory left out of the hash, so that
  # another checkout of the same commit (a CI clone beside a working tree) hits the same cache.
  # The sloppiness lets ccache cache the units that use a precompiled header (below).
  set(FREEHOI_LAUNCHER ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${CMAKE_SOURCE_DIR} CCACHE_NOHASHDIR=1
                       CCACHE_SLOPPINESS=pch_defines,time_macros,include_file_mtime,include_file_ctime
                       ${CCACHE})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${FREEHOI_LAUNCHER})
  set(CMAKE_C_COMPILER_LAUNCHER ${FREEHOI_LAUNCHER})
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-fpch-preprocess)  # what ccache needs to see GCC's precompiled headers
  endif()
endif()

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
# Unity builds: CMake compiles each target's units in batches of 8, each batch one file that
# includes its units. The big headers (Eigen, OpenCV, CLI11, nlohmann-json, libtorch) are then
# parsed, and their inline code generated, once a batch instead of once a unit. CLI11 2.1 is
# header-only, so every command file generated the whole of CLI11 again. The ASan build of
# freehoi, freehoi_tests and freehoi_core_tests took 531 s instead of 1004 s (2 cores, no
# compiler cache, one after the other). A clash of two units' file-local names is a compile
# error: rename one. FREEHOI_UNITY_BUILD=OFF compiles each unit alone: faster to rebuild after
# editing one file, and it shows a unit that does not include what it uses (the TSan build,
# scripts/build tsan, is built so).
option(FREEHOI_UNITY_BUILD "compile each target's units in batches of 8 (faster full builds)" ON)
set(CMAKE_UNITY_BUILD ${FREEHOI_UNITY_BUILD})
set(CMAKE_UNITY_BUILD_BATCH_SIZE 8)
# Build time (CI builds the tree twice, release and sanitizers, on 2 cores): debug information
# as line tables only, which backtraces and sanitizer reports need, at a fraction of full -g's
# compile and link time; lld links where it is installed. FREEHOI_FULL_DEBUG_INFO=ON for a
# debugger session.
option(FREEHOI_FULL_DEBUG_INFO "full -g debug information" OFF)
if(NOT FREEHOI_FULL_DEBUG_INFO)
  add_compile_options(-g1)
endif()
find_program(FREEHOI_LLD ld.lld)
if(FREEHOI_LLD)
  add_link_options(-fuse-ld=lld)
endif()
# Debug builds (the sanitizer build's tests among them) check every component access a system
# makes against its declaration (engine/declared_access.hpp).
add_compile_definitions($<$<CONFIG:Debug>:FREEHOI_CHECK_ACCESS>)
if(FREEHOI_SANITIZE STREQUAL "address")
  # vptr is off: oneTBB 2021.8 flow-graph tasks trip its downcast check although they are
  # valid objects (the allocator constructs them in place), so every graph run would abort.
  # -O1, as the ASan documentation advises: at -O0 the Eigen-heavy tests ran 20-30x slower than
  # release and made most of CI's time; asserts stay on (the build type is Debug).
  # Three of UBSan's checks are off because GCC's code for them (a test before every member
  # access and every pointer step) made a third of this build's compile time, and the others
  # cover what they would find: null (ASan reports the dereference as a SEGV with its stack),
  # alignment (x86-64 loads need none; a misaligned SIMD load still faults under ASan) and
  # pointer-overflow (a wrapped pointer that is read is an ASan out-of-bounds report).
  set(FREEHOI_UBSAN_OFF -fno-sanitize=vptr,null,alignment,pointer-overflow)
  add_compile_options(-O1 -fsanitize=address,undefined ${FREEHOI_UBSAN_OFF} -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined ${FREEHOI_UBSAN_OFF})
elseif(FREEHOI_SANITIZE STREQUAL "thread")
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

if(FREEHOI_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "FREEHOI_FUZZ needs clang (CXX=clang++): libFuzzer is clang's")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize=vptr
                      -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined -fno-sanitize=vptr)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(ZLIB REQUIRED)  # HDF5's own deflate dependency; freehoi deflates chunks itself
find_package(nlohmann_json REQUIRED)

# Core: the ECS, the scheduler, the pipeline helper and the store. It knows no product
# component: products give it a ComponentCatalog (components and index columns).
add_library(freehoi_core
  engine/field.cpp engine/schema.cpp engine/registry.cpp engine/scheduler.cpp
  engine/cancellation.cpp engine/progress.cpp engine/query.cpp engine/catalog.cpp
  engine/entity_json.cpp engine/failure.cpp engine/pipeline.cpp engine/part.cpp
  engine/step_pipeline.cpp engine/process_memory.cpp engine/run_settings.cpp
  engine/store/hdf5.cpp engine/store/chunk_codec.cpp engine/store/dataset_writer.cpp
  engine/store/shard_buffer.cpp engine/store/shard_file.cpp engine/store/store_writer.cpp
  engine/store/store_reader.cpp engine/store/chunk_reader.cpp engine/store/index_table.cpp
  engine/store/merge_stores.cpp engine/store/review_shards.cpp)
target_include_directories(freehoi_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${HDF5_INCLUDE_DIRS})
# Precompiled headers: the big headers nearly every unit includes, parsed once per target.
set(FREEHOI_COMMON_HEADERS <algorithm> <functional> <map> <memory> <string> <unordered_map>
    <vector> <Eigen/Core> <nlohmann/json.hpp>)
target_precompile_headers(freehoi_core PRIVATE ${FREEHOI_COMMON_HEADERS})
target_link_libraries(freehoi_core PUBLIC Eigen3::Eigen TBB::tbb ${HDF5_C_LIBRARIES}
  nlohmann_json::nlohmann_json PRIVATE ZLIB::ZLIB ${CMAKE_DL_LIBS})

if(FREEHOI_FUZZ)
  add_subdirectory(tests/fuzz)
  return()
endif()

if(FREEHOI_CORE_ONLY)
  if(FREEHOI_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests/engine)
  endif()
  return()
endif()

find_package(assimp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nanoflann REQUIRED)
find_package(Ceres REQUIRED)
# BLAS. Ceres links ATLAS's libf77blas and libtorch links libblas.so.3; in one process the
# library loaded first provides sgemm_ to both. ATLAS is serial, so libtorch's matrix products
# did not use --threads. OpenBLAS (libopenblas0-openmp, scripts/setup) named first in every
# executable provides them instead, threaded through OpenMP as at::set_num_threads sets it.
# Names library VAR (found by NAMES) first in every executable, needed whether or not the
# executable calls it, so its symbols come before those of later libraries; WARNING if missing.
function(freehoi_link_first var names warning)
  find_library(${var} NAMES ${names})
  if(${var})
    string(APPEND CMAKE_EXE_LINKER_FLAGS
           " -Wl,--push-state,--no-as-needed ${${var}} -Wl,--pop-state")
    set(CMAKE_EXE_LINKER_FLAGS "${CMAKE_EXE_LINKER_FLAGS}" PARENT_SCOPE)
  else()
    message(WARNING "${warning}")
  endif()
endfunction()
freehoi_link_first(FREEHOI_OPENBLAS "libopenblas.so.0;openblas"
  "OpenBLAS not found: libtorch's matrix products run on ATLAS, one thread")
# The allocator. libtorch has no caching allocator on the CPU: every op's result is a fresh
# malloc. glibc serves the large ones (a batch's activations, tens of MB) with mmap and unmaps
# them at free, so each training step page-faulted and zeroed its activations anew: half or
# more of a step's time at the paper's sizes (bench/touch_bench.cpp). tcmalloc
# (libtcmalloc-minimal4, scripts/setup) keeps freed spans for reuse, but keeps them resident
# too: a long build-dataset run's peak grew with its length on it, not on glibc. So freehoi
# preloads it for its libtorch commands only (cli/allocator.hpp), and the executables that run
# libtorch in-process link it first (freehoi_use_tcmalloc). Not in the sanitizer builds, which
# bring their own allocator.
if(FREEHOI_SANITIZE STREQUAL "")
  find_library(FREEHOI_TCMALLOC NAMES libtcmalloc_minimal.so.4 tcmalloc_minimal)
  if(NOT FREEHOI_TCMALLOC)
    message(WARNING "tcmalloc not found: train and generate run on glibc's malloc, training "
                    "steps about 2x slower")
  endif()
endif()
function(freehoi_use_tcmalloc target)
  if(FREEHOI_TCMALLOC)
    target_link_options(${target} BEFORE PRIVATE
      "SHELL:-Wl,--push-state,--no-as-needed ${FREEHOI_TCMALLOC} -Wl,--pop-state")
  endif()
endfunction()
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d features2d videoio video)

find_package(OpenSSL REQUIRED COMPONENTS Crypto)  # SHA-256 of checkpoint files
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)  # the review page's server

find_package(PCL 1.13 REQUIRED COMPONENTS common kdtree search features registration io)

# The point-cloud work on PCL, in a library of its own so PCL's headers and definitions stay
# out of the rest.
add_library(freehoi_pointcloud systems/recon/contact_zone_icp.cpp systems/mesh/point_normals.cpp
  systems/mesh/pcd_file.cpp)
target_include_directories(freehoi_pointcloud PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
  PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(freehoi_pointcloud PRIVATE ${PCL_DEFINITIONS})
# Only the PCL libraries used (PCL_LIBRARIES would add VTK's rendering and Qt).
target_link_libraries(freehoi_pointcloud PUBLIC Eigen3::Eigen
  PRIVATE pcl_common pcl_kdtree pcl_search pcl_features pcl_registration pcl_io)

# Systems and graphs of the pipeline stages.
add_library(freehoi_systems
  components/catalog.cpp
  systems/data/data_dir.cpp systems/data/feature_file.cpp systems/data/file_digest.cpp
  systems/mesh/mesh_file.cpp systems/mesh/import_mesh.cpp systems/mesh/sample_points.cpp
  systems/mesh/export_mesh.cpp systems/mesh/seal.cpp systems/mesh/mesh_distance.cpp
  systems/mesh/vertex_normals.cpp
  systems/contact/contact_map.cpp systems/contact/part_contacts.cpp
  systems/mesh/solid_grid.cpp systems/eval/metrics.cpp systems/eval/diversity.cpp
  systems/eval/point_features.cpp systems/eval/sample_metrics.cpp systems/eval/hand_features.cpp
  systems/eval/penetration_quality.cpp
  systems/hand/hand_model.cpp systems/hand/webxr_hand.cpp systems/hand/mediapipe_hands.cpp systems/hand/hand_model_file.cpp
  systems/hand/hand_jacobian.cpp systems/hand/hand_parts.cpp systems/hand/pose_hand_system.cpp
  systems/hand/scripted_placement.cpp systems/hand/perturb_pose.cpp
  systems/physics/hand_physics.cpp systems/physics/losses.cpp systems/physics/refinement_loss.cpp
  systems/physics/refine_hand.cpp systems/physics/contact_closing.cpp
  systems/video/annotations.cpp systems/video/clip_filter.cpp systems/video/masks.cpp
  systems/video/o2hoi_pairing.cpp systems/video/ecc_affine.cpp
  systems/video/something_else_index.cpp systems/video/json_entries.cpp
  systems/video/video_reader.cpp systems/video/select_clip.cpp systems/video/pair_o2hoi.cpp
  systems/video/contact_sheet.cpp
  systems/synth/synthetic_clip.cpp systems/synth/adapter_files.cpp systems/synth/recovery.cpp
  systems/synth/input_profile.cpp systems/synth/everyday_objects.cpp
  systems/hand/hand_transform.cpp
  systems/recon/instantmesh_frame.cpp systems/recon/soft_silhouette.cpp
  systems/recon/elevation_search.cpp systems/recon/camera_alignment.cpp
  systems/recon/alignment_starts.cpp systems/recon/hand_image_agreement.cpp
  systems/recon/hand_files.cpp systems/recon/hand_init.cpp systems/recon/hand_refinement.cpp systems/recon/object_source.cpp
  systems/recon/object_scale.cpp systems/recon/hand_depth.cpp systems/recon/focal_from_depth.cpp systems/recon/recon_systems.cpp
  systems/recon/hand_object_systems.cpp systems/recon/recon_sheet.cpp
  systems/caption/dsc.cpp systems/caption/captions_system.cpp systems/split/dataset_split.cpp
  systems/scale/slurm_script.cpp
  systems/review/review_server.cpp systems/review/review_page.cpp
  systems/review/guarded_http_server.cpp
  systems/render/camera.cpp systems/render/rasterizer.cpp systems/render/previews.cpp
  systems/render/contact_heat.cpp
  systems/touch/model_points.cpp  # the cloud a model was trained on, resampled: no torch
  systems/touch/epoch_order.cpp  # how a training epoch draws its samples: no torch
  systems/touch/lr_schedule.cpp  # the rate of each training step: no torch
  systems/touch/tta_system.cpp  # TOUCH's test-time adaptation: physics only, no torch
  systems/touch/settle_contact_system.cpp  # generated hands pushed out, closed onto the object: no torch
  systems/touch/contact_fit.cpp  # the ContactGen-style baseline's hand placement: no torch
  graphs/import_meshes.cpp graphs/evaluate.cpp graphs/hoi_demo.cpp graphs/construct.cpp
  graphs/contacts.cpp graphs/demo.cpp graphs/reconstruct.cpp graphs/dsc_prompts.cpp
  graphs/split_store.cpp graphs/build_dataset.cpp graphs/object_actions.cpp graphs/synth_hoi.cpp
  graphs/inspect_store.cpp graphs/export_entity.cpp graphs/review.cpp graphs/merge.cpp
  graphs/hand_info.cpp graphs/synth_clips.cpp graphs/synth_objects.cpp graphs/slurm.cpp)
target_link_libraries(freehoi_systems PUBLIC freehoi_core ${OpenCV_LIBS} PRIVATE assimp::assimp
  nanoflann::nanoflann Ceres::ceres freehoi_pointcloud PkgConfig::HTTPLIB OpenSSL::Crypto)
target_include_directories(freehoi_systems PUBLIC ${OpenCV_INCLUDE_DIRS})
target_precompile_headers(freehoi_systems PRIVATE ${FREEHOI_COMMON_HEADERS} <Eigen/Geometry>
  <opencv2/core.hpp>)
# The source tree's path on data_dir.cpp alone: a path in every unit's flags would make each
# clone's units miss the compiler cache (ccache hashes -D values as they are).
set_source_files_properties(systems/data/data_dir.cpp PROPERTIES
  COMPILE_DEFINITIONS FREEHOI_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

# TOUCH (paper §4) on libtorch, in a library of its own: torch's headers (about 15 s and 1 GB
# a file to compile) stay in systems/touch/*.cpp; the CLI sees only torch-free headers.
find_package(Torch REQUIRED)
add_library(freehoi_touch
  systems/touch/text_hash.cpp systems/touch/touch_model.cpp systems/touch/hand_autograd.cpp
  systems/touch/touch_losses.cpp systems/touch/touch_data.cpp systems/touch/touch_batch.cpp
  systems/touch/loss_curve.cpp systems/touch/touch_train.cpp systems/touch/touch_generator.cpp
  systems/touch/generate_system.cpp systems/touch/physics_autograd.cpp
  systems/touch/refiner_scene.cpp systems/touch/random_draws.cpp systems/touch/micro_batch.cpp
  systems/touch/intra_op_threads.cpp systems/touch/checkpoint_files.cpp
  systems/touch/weight_average.cpp systems/touch/run_vocabulary.cpp graphs/generate.cpp)
# OpenMP: intra_op_threads.cpp sets libtorch's and OpenBLAS's OpenMP threads per thread.
find_package(OpenMP REQUIRED COMPONENTS CXX)
target_link_libraries(freehoi_touch PUBLIC freehoi_systems PRIVATE ${TORCH_LIBRARIES}
  OpenMP::OpenMP_CXX)
target_compile_options(freehoi_touch PRIVATE ${TORCH_CXX_FLAGS})
target_include_directories(freehoi_touch SYSTEM PRIVATE ${TORCH_INCLUDE_DIRS})
# torch/torch.h is about 15 s and 1 GB a unit: once for the library.
target_precompile_headers(freehoi_touch PRIVATE <torch/torch.h> ${FREEHOI_COMMON_HEADERS})

# The command line: main, the command table, and one file per command (cli/commands/), in two
# executables (cli/libtorch_process.hpp): freehoi links no libtorch, whose static initialisers
# cost every process about 0.5 s of CPU (1.4 s under ASan), and runs train and generate in
# freehoi-touch, the same commands linked with freehoi_touch.
file(GLOB FREEHOI_COMMANDS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/commands/*.cpp)
add_library(freehoi_cli OBJECT cli/allocator.cpp cli/command_line.cpp cli/command_table.cpp
  cli/libtorch_process.cpp cli/run_flags.cpp cli/stage_flags.cpp cli/print.cpp
  cli/import_report.cpp ${FREEHOI_COMMANDS})
target_link_libraries(freehoi_cli PUBLIC freehoi_systems CLI11::CLI11)
# CLI11 is header-only and costs seconds a file: compiled once for every command.
target_precompile_headers(freehoi_cli PRIVATE <CLI/CLI.hpp> <nlohmann/json.hpp>)
if(FREEHOI_TCMALLOC)
  target_compile_definitions(freehoi_cli PRIVATE FREEHOI_TCMALLOC_PATH="${FREEHOI_TCMALLOC}")
endif()
add_executable(freehoi cli/main.cpp cli/without_libtorch.cpp)
target_link_libraries(freehoi PRIVATE freehoi_cli)
add_executable(freehoi-touch cli/main.cpp cli/with_libtorch.cpp)
target_link_libraries(freehoi-touch PRIVATE freehoi_cli freehoi_touch)
add_dependencies(freehoi freehoi-touch)  # freehoi runs it

# `cmake --install build --prefix P`: P/bin/freehoi and its data in P/share/freehoi (the
# action-group table, the open data scripts/fetch-data gathered: the hand model, meshes and
# images the demo and synth-clips use, and the shipped models). The binary finds them relative
# to itself.
include(GNUInstallDirs)
install(TARGETS freehoi freehoi-touch RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES data/action_groups.json DESTINATION ${CMAKE_INSTALL_DATADIR}/freehoi)
install(DIRECTORY data/open/ DESTINATION ${CMAKE_INSTALL_DATADIR}/freehoi/open OPTIONAL
  PATTERN videos EXCLUDE)  # vtest.avi is a test input, not data a user needs
# The shipped TOUCH model (scripts/train-default): `generate --model touch-default`.
install(DIRECTORY models/ DESTINATION ${CMAKE_INSTALL_DATADIR}/freehoi/models)

if(FREEHOI_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FREEHOI_BUILD_BENCH)
  add_subdirectory(bench)
endif()
