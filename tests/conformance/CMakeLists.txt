# Cross-plugin contract suites (label plugin): the plugins are loaded from the build tree.
# The suite's TEST_Ps are compiled into each test program (a static library would be dropped).
add_executable(map_conformance_tests map_conformance.cpp map_conformance_test.cpp)
target_include_directories(map_conformance_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(map_conformance_tests PRIVATE mavex_core GTest::gtest_main GTest::gmock)
add_dependencies(map_conformance_tests mavex_octree_map mavex_block_map mavex_octomap_map)
gtest_discover_tests(map_conformance_tests PROPERTIES LABELS plugin ENVIRONMENT "MAVEX_PLUGIN_PATH=")
