# The contract suites, one per role (docs/writing-a-plugin.md, "Contract suites"), installed with
# the SDK as mavex::conformance: an INTERFACE target whose sources compile into the test program
# that links it (a static library's TEST_Ps would be dropped by the linker).
set(conformance_sources scene.cpp map_conformance.cpp sensor_conformance.cpp vehicle_conformance.cpp
    path_planner_conformance.cpp goal_selector_conformance.cpp utility_conformance.cpp)
add_library(mavex_conformance INTERFACE)
add_library(mavex::conformance ALIAS mavex_conformance)
set_target_properties(mavex_conformance PROPERTIES EXPORT_NAME conformance)
foreach(source ${conformance_sources})
  target_sources(mavex_conformance INTERFACE
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/src/${source}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_DATADIR}/mavex/conformance/${source}>)
endforeach()
target_include_directories(mavex_conformance INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(mavex_conformance INTERFACE mavex::core GTest::gtest GTest::gmock)
install(TARGETS mavex_conformance EXPORT mavexTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY src/ DESTINATION ${CMAKE_INSTALL_DATADIR}/mavex/conformance)

# Every shipped plugin and the out-of-tree example (label plugin: loaded from the build tree).
add_executable(conformance_tests shipped_conformance_test.cpp)
target_link_libraries(conformance_tests PRIVATE mavex::conformance GTest::gtest_main)
add_dependencies(conformance_tests mavex_octree_map mavex_block_map mavex_octomap_map mavex_depth_camera mavex_multirotor
  mavex_rrt_star_planner mavex_lattice_shortest_planner mavex_lattice_coverage_planner
  mavex_nearest_frontier_selector mavex_frontier_entropy_selector mavex_frontier_tour_selector mavex_nbvp_selector
  mavex_lattice_gain_selector mavex_sparse_entropy_utility mavex_lattice_info_gain_utility mavex_zbuffer_coverage_utility)
gtest_discover_tests(conformance_tests PROPERTIES LABELS plugin ENVIRONMENT "MAVEX_PLUGIN_PATH=" DISCOVERY_TIMEOUT 60)
