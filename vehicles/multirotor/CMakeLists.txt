# The model is a plain static library so its tests need no plugin loader; the plugin wraps it.
mavex_algorithm(mavex_multirotor_model SOURCES src/multirotor_model.cpp src/trajectory.cpp src/dynamic_model.cpp)

mavex_add_plugin(mavex_multirotor SOURCES src/multirotor_plugin.cpp LINK mavex_multirotor_model)

if(MAVEX_BUILD_TESTS)
  add_executable(multirotor_tests tests/multirotor_model_test.cpp tests/multirotor_plugin_test.cpp
                                tests/trajectory_test.cpp tests/dynamic_model_test.cpp)
  target_link_libraries(multirotor_tests PRIVATE mavex_multirotor_model GTest::gtest_main GTest::gmock)
  target_compile_definitions(multirotor_tests PRIVATE MAVEX_PLUGIN_FILE="$<TARGET_FILE:mavex_multirotor>")
  add_dependencies(multirotor_tests mavex_multirotor)
  gtest_discover_tests(multirotor_tests PROPERTIES LABELS "unit;plugin")
endif()

# Google Benchmark: the time queries and steps, kinematic against dynamic (not a test; run by hand).
if(MAVEX_BUILD_BENCHMARKS)
  add_executable(multirotor_benchmarks benchmarks/multirotor_benchmark.cpp)
  target_link_libraries(multirotor_benchmarks PRIVATE mavex_multirotor_model benchmark::benchmark)
endif()
