# An out-of-tree mavex plugin: builds against an installed mavex, installs next to its plugins.
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/path/to/mavex/prefix
#   cmake --build build && cmake --install build
cmake_minimum_required(VERSION 3.22)
project(acme_planner LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(mavex 0.1 REQUIRED)

# One call: a MODULE library with hidden symbols, linked to mavex::core, installed into the
# plugin folder of the mavex it was found in (where `mavex` looks without any variable).
mavex_add_plugin(acme_planner SOURCES src/straight_line_planner.cpp)

# mavex's contract suite for path planners, run on this plugin once it is installed (the suite
# finds plugins where mavex does): ctest after cmake --install.
find_package(GTest)
if(GTest_FOUND AND TARGET mavex::conformance)
  enable_testing()
  add_executable(acme_conformance_tests tests/conformance_test.cpp)
  target_link_libraries(acme_conformance_tests PRIVATE mavex::conformance GTest::gtest_main)
  include(GoogleTest)
  gtest_discover_tests(acme_conformance_tests)
endif()
