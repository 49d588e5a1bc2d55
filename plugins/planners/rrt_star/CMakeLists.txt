# rrt_star: OMPL informed RRT* path planner. OMPL 1.5.2's CMake package has no imported target.
add_library(mavex_rrt_star STATIC src/rrt_star.cpp)
target_include_directories(mavex_rrt_star PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_include_directories(mavex_rrt_star SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(mavex_rrt_star PUBLIC mavex_core PRIVATE ${MAVEX_OMPL_LIBRARY})
set_target_properties(mavex_rrt_star PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

mavex_add_plugin(mavex_rrt_star_planner SOURCES src/rrt_star_plugin.cpp LINK mavex_rrt_star)

if(MAVEX_BUILD_TESTS)
  add_executable(rrt_star_tests tests/rrt_star_test.cpp)
  target_link_libraries(rrt_star_tests PRIVATE mavex_rrt_star mavex_test_support GTest::gtest_main GTest::gmock)
  gtest_discover_tests(rrt_star_tests PROPERTIES LABELS unit)
endif()
