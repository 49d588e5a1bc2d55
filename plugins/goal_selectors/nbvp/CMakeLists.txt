# nbvp: receding-horizon next-best-view planning (Bircher et al. 2016), the seed-001 baseline.
add_library(mavex_nbvp STATIC src/nbvp.cpp)
target_include_directories(mavex_nbvp PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(mavex_nbvp PUBLIC mavex_core)
set_target_properties(mavex_nbvp PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

mavex_add_plugin(mavex_nbvp_selector SOURCES src/nbvp_plugin.cpp LINK mavex_nbvp)

if(MAVEX_BUILD_TESTS)
  add_executable(nbvp_tests tests/nbvp_test.cpp)
  target_link_libraries(nbvp_tests PRIVATE mavex_nbvp mavex_test_support GTest::gtest_main GTest::gmock)
  gtest_discover_tests(nbvp_tests PROPERTIES LABELS unit)
endif()
