# libmavex_sim: the host — the experiment schema (experiment.h), the simulator and judge (world
# files, the Embree scene, ground-truth metrics), the mission loop and its run directory.
add_library(mavex_sim STATIC
  src/catalog.cpp
  src/config_document.cpp
  src/experiment.cpp
  src/files.cpp
  src/ground_truth.cpp
  src/surface_faces.cpp
  src/loaded_world.cpp
  src/mesh_world.cpp
  src/mission.cpp
  src/mission/frames_ahead.cpp
  src/mission/frontier_ledger.cpp
  src/mission/frontier_reach.cpp
  src/mission/judge.cpp
  src/mission/run_files.cpp
  src/mission/watchdog.cpp
  src/mission/assembly.cpp
  src/path_check.cpp
  src/replay.cpp
  src/world_file.cpp)
mavex_fuzzed_sources(src/config_document.cpp src/experiment.cpp src/world_file.cpp)  # tests/fuzz
target_include_directories(mavex_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mavex_sim PUBLIC mavex_core nlohmann_json::nlohmann_json PRIVATE embree assimp::assimp Boost::filesystem Threads::Threads)
target_compile_definitions(mavex_sim PRIVATE MAVEX_SOURCE_WORLDS_DIR="${PROJECT_SOURCE_DIR}/configs/worlds")

install(DIRECTORY ${PROJECT_SOURCE_DIR}/configs/worlds/ DESTINATION ${CMAKE_INSTALL_DATADIR}/mavex/worlds)

if(MAVEX_BUILD_TESTS)
  add_executable(sim_tests tests/experiment_test.cpp tests/world_file_test.cpp tests/mesh_world_test.cpp tests/ground_truth_test.cpp tests/path_check_test.cpp tests/frontier_reach_test.cpp tests/replay_test.cpp tests/mission_parts_test.cpp)
  target_link_libraries(sim_tests PRIVATE mavex_sim mavex_test_support GTest::gtest_main GTest::gmock)
  target_compile_definitions(sim_tests PRIVATE MAVEX_WORLDS_DIR="${PROJECT_SOURCE_DIR}/configs/worlds")
  gtest_discover_tests(sim_tests PROPERTIES LABELS unit)
endif()

# Google Benchmark: distance to the surface, Embree against FCL (not a test; run by hand).
if(MAVEX_BUILD_BENCHMARKS)
  add_executable(sim_benchmarks benchmarks/distance_benchmark.cpp)
  target_link_libraries(sim_benchmarks PRIVATE mavex_sim fcl benchmark::benchmark)
endif()

# Assembling a run from the shipped plugins (label plugin: loaded from the build tree).
if(MAVEX_BUILD_TESTS)
  add_executable(sim_plugin_tests tests/assembly_test.cpp)
  target_link_libraries(sim_plugin_tests PRIVATE mavex_sim GTest::gtest_main GTest::gmock)
  target_compile_definitions(sim_plugin_tests PRIVATE MAVEX_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
  add_dependencies(sim_plugin_tests mavex_octree_map mavex_depth_camera mavex_multirotor mavex_rrt_star_planner
                   mavex_nearest_frontier_selector mavex_nbvp_selector)
  gtest_discover_tests(sim_plugin_tests PROPERTIES LABELS plugin ENVIRONMENT "MAVEX_PLUGIN_PATH=")
endif()
