add_executable(core_tests
  config_test.cpp
  interfaces_test.cpp
  morton_test.cpp
  octomap_format_test.cpp
  parallel_test.cpp
  postconditions_test.cpp
  sphere_flood_test.cpp
  types_test.cpp)
target_link_libraries(core_tests PRIVATE mavex_core GTest::gtest_main GTest::gmock)
gtest_discover_tests(core_tests PROPERTIES LABELS unit)
target_link_libraries(core_tests PRIVATE mavex_test_support)
