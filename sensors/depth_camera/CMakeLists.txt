mavex_algorithm(mavex_depth_camera_renderer SOURCES src/pinhole_renderer.cpp src/raster_renderer.cpp LINK Threads::Threads)

mavex_add_plugin(mavex_depth_camera SOURCES src/depth_camera_plugin.cpp LINK mavex_depth_camera_renderer)

if(MAVEX_BUILD_TESTS)
  add_executable(depth_camera_tests tests/depth_camera_test.cpp tests/raster_test.cpp)
  target_link_libraries(depth_camera_tests PRIVATE mavex_sim mavex_depth_camera_renderer GTest::gtest_main GTest::gmock)
  target_compile_definitions(depth_camera_tests PRIVATE MAVEX_PLUGIN_FILE="$<TARGET_FILE:mavex_depth_camera>")
  add_dependencies(depth_camera_tests mavex_depth_camera)
  gtest_discover_tests(depth_camera_tests PROPERTIES LABELS "unit;plugin")
endif()
