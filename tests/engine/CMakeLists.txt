# The engine's tests: they use only freehoi_core and the test catalog of test_catalog.hpp, so
# they build and run without any product code or library (FREEHOI_CORE_ONLY=ON builds only
# them; the ThreadSanitizer build is that configuration).
if(NOT TARGET GTest::gtest_main)
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
include(GoogleTest)

add_executable(freehoi_core_tests
  ../test_util.cpp test_catalog.cpp
  test_registry.cpp test_query.cpp test_scheduler.cpp test_pipeline.cpp test_step_pipeline.cpp
  test_progress.cpp test_utf8.cpp test_settings.cpp
  store/test_store_roundtrip.cpp store/test_store_corrupt.cpp
  store/test_store_errors.cpp store/test_review_shards.cpp)
target_link_libraries(freehoi_core_tests PRIVATE freehoi_core GTest::gtest_main)
target_precompile_headers(freehoi_core_tests PRIVATE <gtest/gtest.h> ${FREEHOI_COMMON_HEADERS})
target_include_directories(freehoi_core_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
# freehoi_test_paths(NAME [DEFINITION...]): an object library of tests/build_paths.cpp with the
# trees, Python and the caller's test cache defined on it alone (tests/build_paths.hpp says why),
# plus the given definitions. Defined here, the first test directory read in every build; the
# product's tests add the binary and the build tree (tests/CMakeLists.txt).
function(freehoi_test_paths name)
  add_library(${name} OBJECT ${PROJECT_SOURCE_DIR}/tests/build_paths.cpp)
  target_compile_definitions(${name} PRIVATE
    FREEHOI_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    FREEHOI_PYTHON="/usr/bin/python3"
    FREEHOI_TEST_CACHE_DIR="${CMAKE_CURRENT_BINARY_DIR}/test-cache"
    ${ARGN})
endfunction()
freehoi_test_paths(freehoi_core_test_paths)
target_link_libraries(freehoi_core_tests PRIVATE freehoi_core_test_paths)
gtest_discover_tests(freehoi_core_tests PROPERTIES LABELS engine DISCOVERY_TIMEOUT 120)
