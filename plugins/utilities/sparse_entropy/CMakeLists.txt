# sparse_entropy: seed 001's 360-degree sparse entropy raycast and yaw window (a Utility).
add_library(mavex_sparse_entropy STATIC src/sparse_entropy.cpp)
target_include_directories(mavex_sparse_entropy PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(mavex_sparse_entropy PUBLIC mavex_core)
set_target_properties(mavex_sparse_entropy PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

mavex_add_plugin(mavex_sparse_entropy_utility SOURCES src/sparse_entropy_plugin.cpp LINK mavex_sparse_entropy)

if(MAVEX_BUILD_TESTS)
  add_executable(sparse_entropy_tests tests/sparse_entropy_test.cpp)
  target_link_libraries(sparse_entropy_tests PRIVATE mavex_sparse_entropy mavex_test_support GTest::gtest_main GTest::gmock)
  gtest_discover_tests(sparse_entropy_tests PROPERTIES LABELS unit)
endif()
