find_package(GTest REQUIRED)
include(GoogleTest)

# The engine's own tests (no product code): tests/engine/CMakeLists.txt.
add_subdirectory(engine)

# The product's tests: components, systems, graphs and the CLI.
set(FREEHOI_PRODUCT_TESTS
  cli/test_allocator.cpp
  cli/test_commands.cpp
  cli/test_libtorch_process.cpp
  cli/test_touch_default.cpp
  components/test_catalog.cpp
  graphs/test_import_meshes.cpp
  graphs/test_import_crash.cpp
  graphs/test_contacts.cpp
  graphs/test_install.cpp
  graphs/test_reconstruct.cpp
  graphs/test_parts_merge.cpp
  graphs/test_slurm.cpp
  graphs/test_synth_hoi.cpp
  graphs/test_synth_objects.cpp
  systems/mesh/test_mesh_import.cpp
  systems/mesh/test_sample_points.cpp
  systems/mesh/test_solid_grid.cpp
  systems/mesh/test_point_cloud_files.cpp
  systems/contact/test_contact_map.cpp
  systems/eval/test_metrics.cpp
  systems/eval/test_evaluate.cpp
  systems/hand/test_hand_model.cpp
  systems/hand/test_hand_parts.cpp
  systems/hand/test_mediapipe_hands.cpp
  systems/render/test_rasterizer.cpp
  systems/physics/test_losses.cpp
  systems/physics/test_refine_hand.cpp
  systems/test_cli_hoi.cpp
  systems/video/test_video.cpp
  systems/video/test_something_else_index.cpp
  systems/recon/test_soft_silhouette.cpp
  systems/recon/test_hand_init.cpp
  systems/recon/test_camera_alignment.cpp systems/recon/test_hand_image_agreement.cpp
  systems/recon/test_hand_object_systems.cpp
  systems/recon/test_contact_zone_icp.cpp
  systems/recon/test_hand_depth.cpp
  systems/recon/test_focal_from_depth.cpp
  systems/recon/test_hand_refinement.cpp
  systems/physics/test_contact_closing.cpp
  systems/caption/test_dsc.cpp
  systems/split/test_split.cpp
  systems/synth/test_recovery.cpp
  systems/synth/test_everyday_objects.cpp
  systems/touch/test_contact_fit.cpp
  systems/touch/test_model_points.cpp
  systems/touch/test_epoch_order.cpp
  systems/touch/test_lr_schedule.cpp)

# What the product's tests know of the build (build_paths.hpp): the binary, the trees and
# Python, defined on build_paths.cpp alone so that the test units' flags hold no path (a second
# clone's units then hit the compiler cache); whether the build is sanitized, on every test unit.
freehoi_test_paths(freehoi_product_test_paths  # tests/engine/CMakeLists.txt
  FREEHOI_BIN="$<TARGET_FILE:freehoi>" FREEHOI_BUILD_DIR="${PROJECT_BINARY_DIR}")
function(freehoi_test_definitions target)
  target_compile_definitions(${target} PRIVATE FREEHOI_SANITIZED=$<BOOL:${FREEHOI_SANITIZE}>)
  target_link_libraries(${target} PRIVATE freehoi_product_test_paths)
endfunction()

# The product tests' helpers (test_util, product_util), compiled once for both test binaries.
add_library(freehoi_test_support OBJECT test_util.cpp product_util.cpp)
target_link_libraries(freehoi_test_support PUBLIC freehoi_systems GTest::gtest)
target_include_directories(freehoi_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

add_executable(freehoi_tests ${FREEHOI_PRODUCT_TESTS} ${PROJECT_SOURCE_DIR}/cli/allocator.cpp)
target_link_libraries(freehoi_tests PRIVATE freehoi_test_support freehoi_systems GTest::gtest_main
  GTest::gmock)
target_precompile_headers(freehoi_tests PRIVATE <gtest/gtest.h> ${FREEHOI_COMMON_HEADERS}
  <Eigen/Geometry> <opencv2/core.hpp>)
freehoi_test_definitions(freehoi_tests)
target_include_directories(freehoi_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_dependencies(freehoi_tests freehoi)
gtest_discover_tests(freehoi_tests DISCOVERY_TIMEOUT 120)

# The Python package (python/freehoi) and its plots against freehoi's reader and index,
# through Debian's Python; the stores come from the release binary (the sanitizer builds check
# the C++ side).
if(NOT FREEHOI_SANITIZE)
  add_test(NAME PythonPackage.MatchesFreehoiShowAndQuery
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python/test_freehoi_package.py
            $<TARGET_FILE:freehoi> ${PROJECT_SOURCE_DIR})
  add_test(NAME PythonPackage.PlotsMatchFreehoiQuery
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python/test_plots.py
            $<TARGET_FILE:freehoi> ${PROJECT_SOURCE_DIR})
endif()

# The include graph runs cli -> graphs -> systems -> components -> engine, and libtorch, PCL
# and CLI11 stay out of the headers others include (tests/layering/check_includes.py).
add_test(NAME Layering.IncludesRunOneWay
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/layering/check_includes.py
          ${PROJECT_SOURCE_DIR})

# The fuzz targets (tests/fuzz) replayed without libFuzzer over their seed corpus and the
# inputs of the crashes fuzzing found (tests/fuzz/regressions/<target>), in every build: a
# fixed bug that comes back fails here, under the sanitizers too. Fuzzing itself is
# scripts/fuzz (clang).
set(FREEHOI_FUZZ_TARGETS query annotations hand_files dsc mesh_import shard_reader)
set(fuzz_dir ${CMAKE_CURRENT_SOURCE_DIR}/fuzz)
set(fuzz_work ${CMAKE_CURRENT_BINARY_DIR}/fuzz-work)
# The shard reader's target edits a copy of a real shard: this fixture writes it from
# tests/fuzz/template/ (scripts/fuzz does the same).
add_test(NAME Fuzz.ShardTemplate
  COMMAND sh -c "rm -rf '${fuzz_work}/template' && '$<TARGET_FILE:freehoi>' import-meshes '${fuzz_dir}/template' --out '${fuzz_work}/template' --points 64 --no-progress")
set_tests_properties(Fuzz.ShardTemplate PROPERTIES FIXTURES_SETUP fuzz_shard_template)
foreach(name ${FREEHOI_FUZZ_TARGETS})
  add_executable(replay_${name} fuzz/replay_main.cpp fuzz/fuzz_${name}.cpp fuzz/fuzz_input_file.cpp)
  target_link_libraries(replay_${name} PRIVATE freehoi_systems)
  target_include_directories(replay_${name} PRIVATE ${PROJECT_SOURCE_DIR})
  set(inputs ${fuzz_dir}/corpus/${name})
  if(EXISTS ${fuzz_dir}/regressions/${name})
    list(APPEND inputs ${fuzz_dir}/regressions/${name})
  endif()
  add_test(NAME Fuzz.${name}.Replay COMMAND replay_${name} ${inputs})
  set_tests_properties(Fuzz.${name}.Replay PROPERTIES
    ENVIRONMENT "FREEHOI_FUZZ_SHARD_TEMPLATE=${fuzz_work}/template/shard-000000.h5"
    FIXTURES_REQUIRED fuzz_shard_template)
  add_dependencies(freehoi_tests replay_${name})  # built wherever the tests are (scripts/test)
endforeach()

# The review page in real headless Chromium (tests/review/test_review_page.py; Debian's chromium
# and python3-websocket). Not under the sanitizers: the browser is the slow part, and the review
# shards' C++ is covered by the engine's tests (ReviewShards.*) in every build.
if(NOT FREEHOI_SANITIZE)
  add_test(NAME ReviewPage.RendersInChromiumAndKeepsDecisionsAcrossARestart
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/review/test_review_page.py
            $<TARGET_FILE:freehoi> ${CMAKE_CURRENT_BINARY_DIR}/review-work)
endif()
# The review server against hostile clients (a port in use, slow and greedy connections,
# oversized bodies): in every build, the sanitizers watching the server's threads.
add_test(NAME ReviewServer.WithstandsHostileClients
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/review/test_review_hostile.py
          $<TARGET_FILE:freehoi> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/review-hostile)

# TOUCH on libtorch (systems/touch): an executable of its own, so torch's headers and
# libraries stay out of freehoi_tests.
add_executable(freehoi_touch_tests
  touch/test_touch_model.cpp touch/test_touch_losses.cpp touch/test_touch_train.cpp
  touch/test_micro_batch.cpp)
target_link_libraries(freehoi_touch_tests PRIVATE freehoi_test_support freehoi_touch freehoi_systems
  ${TORCH_LIBRARIES} GTest::gtest_main)
target_compile_options(freehoi_touch_tests PRIVATE ${TORCH_CXX_FLAGS})
# Its four units are one batch in a unity build: there a precompiled header would be compiled
# for that one batch alone (54 s, more than the batch itself).
if(NOT FREEHOI_UNITY_BUILD)
  target_precompile_headers(freehoi_touch_tests PRIVATE <torch/torch.h> <gtest/gtest.h>
    ${FREEHOI_COMMON_HEADERS})
endif()
freehoi_use_tcmalloc(freehoi_touch_tests)
target_include_directories(freehoi_touch_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(freehoi_touch_tests SYSTEM PRIVATE ${TORCH_INCLUDE_DIRS})
freehoi_test_definitions(freehoi_touch_tests)
add_dependencies(freehoi_tests freehoi_touch_tests)  # built wherever the tests are
gtest_discover_tests(freehoi_touch_tests DISCOVERY_TIMEOUT 120)

# The longest tests' COST and the full-length label, set once the tests above are listed.
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_SOURCE_DIR}/test_costs.cmake)
