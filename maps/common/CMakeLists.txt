# Occupancy semantics and the 8^3 block storage shared by the map backends (no plugin glue).
mavex_algorithm(mavex_map_common SOURCES src/block_grid.cpp src/block_grid_integrate.cpp src/block_grid_queries.cpp src/surface_band.cpp)
# The band loop vectorises only when a select may evaluate both sides: these flags change no
# result (no reassociation, IEEE arithmetic), they let the compiler compute masked-off lanes.
set_source_files_properties(src/surface_band.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
target_link_libraries(mavex_map_common PRIVATE octomap)

if(MAVEX_BUILD_TESTS)
  add_executable(map_common_tests tests/block_grid_test.cpp tests/surface_band_test.cpp)
  target_link_libraries(map_common_tests PRIVATE mavex_map_common GTest::gtest_main GTest::gmock)
  gtest_discover_tests(map_common_tests PROPERTIES LABELS unit)
endif()
