# End-to-end: the mavex CLI as a user runs it, and an out-of-tree plugin built against an
# installed copy of mavex.
add_executable(cli_tests cli_test.cpp run_cli_test.cpp sweep_cli_test.cpp view_cli_test.cpp reliability_cli_test.cpp)
target_link_libraries(cli_tests PRIVATE mavex_experiments GTest::gtest_main GTest::gmock nlohmann_json::nlohmann_json octomap)
target_compile_definitions(cli_tests PRIVATE
  MAVEX_EXE="$<TARGET_FILE:mavex>"
  MAVEX_PROBE_DIR="${PROJECT_BINARY_DIR}/tests/plugins"
  MAVEX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(cli_tests mavex mavex_octree_map mavex_block_map mavex_depth_camera mavex_multirotor mavex_rrt_star_planner mavex_nearest_frontier_selector mavex_nbvp_selector mavex_frontier_entropy_selector mavex_sparse_entropy_utility probe_wrong_api probe_failing_selector)
gtest_discover_tests(cli_tests PROPERTIES LABELS integration)

# Install this build into a scratch prefix, build docs/examples/acme_planner against it with
# find_package(mavex), install the example next to the shipped plugins, and check that the
# installed mavex finds it by name with no variable set. The example is built as mavex was: the
# same compiler (the loader checks it) and, in a sanitizer build, the same sanitizers.
set(oot_dir ${CMAKE_CURRENT_BINARY_DIR}/out_of_tree)
string(JOIN " " oot_flags ${MAVEX_SANITIZER_FLAGS})
add_test(NAME out_of_tree_example_builds
  COMMAND ${CMAKE_COMMAND} -DMAVEX_BUILD_DIR=${PROJECT_BINARY_DIR} -DEXAMPLE_DIR=${PROJECT_SOURCE_DIR}/docs/examples/acme_planner
          -DWORK_DIR=${oot_dir} -DEXAMPLE_CXX=${CMAKE_CXX_COMPILER} "-DEXAMPLE_FLAGS=${oot_flags}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/out_of_tree.cmake)
set_tests_properties(out_of_tree_example_builds PROPERTIES LABELS integration FIXTURES_SETUP out_of_tree TIMEOUT 600)

add_executable(out_of_tree_tests out_of_tree_test.cpp)
target_link_libraries(out_of_tree_tests PRIVATE mavex_core mavex_sim mavex_test_support GTest::gtest_main GTest::gmock)
target_compile_definitions(out_of_tree_tests PRIVATE
  MAVEX_OOT_PLUGIN_DIR="${oot_dir}/prefix/${CMAKE_INSTALL_LIBDIR}/mavex/plugins"
  MAVEX_EXAMPLE_CONFIG="${PROJECT_SOURCE_DIR}/docs/examples/acme_planner/example.yaml")
gtest_discover_tests(out_of_tree_tests PROPERTIES LABELS integration FIXTURES_REQUIRED out_of_tree)
