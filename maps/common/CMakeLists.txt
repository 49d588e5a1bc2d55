# Occupancy semantics and the 8^3 block storage shared by the map backends (no plugin glue).
mavex_algorithm(mavex_map_common SOURCES src/block_grid.cpp src/surface_band.cpp)
target_link_libraries(mavex_map_common PRIVATE octomap)

if(MAVEX_BUILD_TESTS)
  add_executable(map_common_tests tests/block_grid_test.cpp tests/surface_band_test.cpp)
  target_link_libraries(map_common_tests PRIVATE mavex_map_common GTest::gtest_main GTest::gmock)
  gtest_discover_tests(map_common_tests PROPERTIES LABELS unit)
endif()
