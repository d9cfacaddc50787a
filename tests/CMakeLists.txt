find_package(GTest REQUIRED)
include(GoogleTest)

set(FREEHOI_TEST_COMMON test_util.cpp)
set(FREEHOI_TSAN_TESTS
  engine/test_scheduler.cpp
  engine/store/test_store_roundtrip.cpp)
set(FREEHOI_OTHER_TESTS
  engine/test_registry.cpp
  engine/test_query.cpp
  engine/store/test_store_crash.cpp
  engine/store/test_store_corrupt.cpp
  systems/mesh/test_mesh_import.cpp
  systems/mesh/test_sample_points.cpp
  systems/contact/test_contact_map.cpp
  systems/eval/test_metrics.cpp
  systems/eval/test_evaluate.cpp
  systems/hand/test_hand_model.cpp
  systems/hand/test_hand_parts.cpp
  systems/render/test_rasterizer.cpp
  systems/physics/test_losses.cpp
  systems/test_cli_hoi.cpp
  systems/video/test_video.cpp
  systems/video/test_something_else_index.cpp)

function(freehoi_test_target name)
  add_executable(${name} ${FREEHOI_TEST_COMMON} ${ARGN})
  target_link_libraries(${name} PRIVATE freehoi_systems GTest::gtest_main GTest::gmock
    nlohmann_json::nlohmann_json)
  target_compile_definitions(${name} PRIVATE
    FREEHOI_BIN="$<TARGET_FILE:freehoi>"
    FREEHOI_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    FREEHOI_PYTHON="/usr/bin/python3"
    FREEHOI_TEST_CACHE_DIR="${CMAKE_CURRENT_BINARY_DIR}/test-cache")
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  add_dependencies(${name} freehoi)
endfunction()

if(FREEHOI_SANITIZE STREQUAL "thread")
  # ThreadSanitizer covers the concurrent parts: the scheduler and the store.
  freehoi_test_target(freehoi_tsan_tests ${FREEHOI_TSAN_TESTS})
  gtest_discover_tests(freehoi_tsan_tests PROPERTIES LABELS tsan DISCOVERY_TIMEOUT 120)
else()
  freehoi_test_target(freehoi_tests ${FREEHOI_TSAN_TESTS} ${FREEHOI_OTHER_TESTS})
  gtest_discover_tests(freehoi_tests DISCOVERY_TIMEOUT 120)
endif()
