# frontier_entropy: seed 001's goal selector (Dai et al. 2020), over a yaw-optimising utility.
add_library(mavex_frontier_entropy STATIC src/frontier_entropy.cpp)
target_include_directories(mavex_frontier_entropy PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(mavex_frontier_entropy PUBLIC mavex_core)
set_target_properties(mavex_frontier_entropy PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

mavex_add_plugin(mavex_frontier_entropy_selector SOURCES src/frontier_entropy_plugin.cpp LINK mavex_frontier_entropy)

if(MAVEX_BUILD_TESTS)
  add_executable(frontier_entropy_tests tests/frontier_entropy_test.cpp)
  target_link_libraries(frontier_entropy_tests PRIVATE mavex_frontier_entropy mavex_sparse_entropy mavex_test_support GTest::gtest_main GTest::gmock)
  gtest_discover_tests(frontier_entropy_tests PROPERTIES LABELS unit)
endif()
