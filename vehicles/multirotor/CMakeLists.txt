# The model is a plain static library so its tests need no plugin loader; the plugin wraps it.
add_library(mavex_multirotor_model STATIC src/multirotor_model.cpp)
target_include_directories(mavex_multirotor_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(mavex_multirotor_model PUBLIC mavex_core)
set_target_properties(mavex_multirotor_model PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

mavex_add_plugin(mavex_multirotor SOURCES src/multirotor_plugin.cpp LINK mavex_multirotor_model)

if(MAVEX_BUILD_TESTS)
  add_executable(multirotor_tests tests/multirotor_model_test.cpp tests/multirotor_plugin_test.cpp)
  target_link_libraries(multirotor_tests PRIVATE mavex_multirotor_model GTest::gtest_main GTest::gmock)
  target_compile_definitions(multirotor_tests PRIVATE MAVEX_PLUGIN_FILE="$<TARGET_FILE:mavex_multirotor>")
  add_dependencies(multirotor_tests mavex_multirotor)
  gtest_discover_tests(multirotor_tests PROPERTIES LABELS "unit;plugin")
endif()
