# libmavex_sim: the host — the experiment schema (experiment.h), the simulator and judge (world
# files, the Embree scene, ground-truth metrics), the mission loop and its run directory.
add_library(mavex_sim STATIC
  src/catalog.cpp
  src/experiment.cpp
  src/files.cpp
  src/ground_truth.cpp
  src/loaded_world.cpp
  src/mesh_world.cpp
  src/mission.cpp
  src/path_check.cpp
  src/replay.cpp
  src/world_file.cpp)
target_include_directories(mavex_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mavex_sim PUBLIC mavex_core nlohmann_json::nlohmann_json PRIVATE embree assimp::assimp Boost::filesystem)
target_compile_definitions(mavex_sim PRIVATE MAVEX_SOURCE_WORLDS_DIR="${PROJECT_SOURCE_DIR}/configs/worlds")

install(DIRECTORY ${PROJECT_SOURCE_DIR}/configs/worlds/ DESTINATION ${CMAKE_INSTALL_DATADIR}/mavex/worlds)

if(MAVEX_BUILD_TESTS)
  add_executable(sim_tests tests/experiment_test.cpp tests/world_file_test.cpp tests/mesh_world_test.cpp tests/ground_truth_test.cpp tests/path_check_test.cpp tests/replay_test.cpp)
  target_link_libraries(sim_tests PRIVATE mavex_sim mavex_test_support GTest::gtest_main GTest::gmock)
  target_compile_definitions(sim_tests PRIVATE MAVEX_WORLDS_DIR="${PROJECT_SOURCE_DIR}/configs/worlds")
  gtest_discover_tests(sim_tests PROPERTIES LABELS unit)
endif()

# Google Benchmark: distance to the surface, Embree against FCL (not a test; run by hand).
if(MAVEX_BUILD_BENCHMARKS)
  add_executable(sim_benchmarks benchmarks/distance_benchmark.cpp)
  target_link_libraries(sim_benchmarks PRIVATE mavex_sim fcl benchmark::benchmark)
endif()
