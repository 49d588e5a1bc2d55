# nearest_frontier: the classic frontier goal selector.
add_library(mavex_nearest_frontier STATIC src/nearest_frontier.cpp)
target_include_directories(mavex_nearest_frontier PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(mavex_nearest_frontier PUBLIC mavex_core)
set_target_properties(mavex_nearest_frontier PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

mavex_add_plugin(mavex_nearest_frontier_selector SOURCES src/nearest_frontier_plugin.cpp LINK mavex_nearest_frontier)

if(MAVEX_BUILD_TESTS)
  add_executable(nearest_frontier_tests tests/nearest_frontier_test.cpp)
  target_link_libraries(nearest_frontier_tests PRIVATE mavex_nearest_frontier mavex_test_support GTest::gtest_main GTest::gmock)
  gtest_discover_tests(nearest_frontier_tests PROPERTIES LABELS unit)
endif()
