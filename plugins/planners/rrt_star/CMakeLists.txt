# rrt_star: OMPL informed RRT* path planner. OMPL 1.5.2's CMake package has no imported target.
mavex_algorithm(mavex_rrt_star SOURCES src/rrt_star.cpp src/lattice_search.cpp LINK ${MAVEX_OMPL_LIBRARY} mavex_lattice)
target_include_directories(mavex_rrt_star SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
mavex_add_plugin(mavex_rrt_star_planner SOURCES src/rrt_star_plugin.cpp LINK mavex_rrt_star)
mavex_unit_tests(rrt_star_tests SOURCES tests/rrt_star_test.cpp tests/tree_reach_test.cpp LINK mavex_rrt_star)
