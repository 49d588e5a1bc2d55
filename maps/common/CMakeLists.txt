# Occupancy semantics and the 8^3 block storage shared by the map backends (no plugin glue).
add_library(mavex_map_common STATIC src/block_grid.cpp)
target_include_directories(mavex_map_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(mavex_map_common PUBLIC mavex_core PRIVATE octomap)
set_target_properties(mavex_map_common PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

if(MAVEX_BUILD_TESTS)
  add_executable(map_common_tests tests/block_grid_test.cpp)
  target_link_libraries(map_common_tests PRIVATE mavex_map_common GTest::gtest_main GTest::gmock)
  gtest_discover_tests(map_common_tests PROPERTIES LABELS unit)
endif()
