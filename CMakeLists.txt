cmake_minimum_required(VERSION 3.22)
project(mavex VERSION 0.1.0 LANGUAGES CXX)

# Plugins are loaded with Boost.DLL and promise no ABI stability: the host and every plugin must be
# built with the same compiler and standard library (checked at load time through the build id).
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
option(MAVEX_BUILD_TESTS "Build the GoogleTest suites" ON)
option(MAVEX_BUILD_BENCHMARKS "Build the Google Benchmark programs (bin/*_benchmarks)" ON)

# One layout for the build tree and the install prefix, so the loader finds the plugins beside
# libmavex_core in both: bin/mavex, lib/libmavex_core.so, lib/mavex/plugins/*.so.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_BINDIR})
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR})
set(MAVEX_PLUGIN_SUBDIR mavex/plugins)
set(MAVEX_BUILD_PLUGIN_DIR ${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}/${MAVEX_PLUGIN_SUBDIR})
set(MAVEX_INSTALL_PLUGIN_DIR ${CMAKE_INSTALL_FULL_LIBDIR}/${MAVEX_PLUGIN_SUBDIR})
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR};$ORIGIN/../..")

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp 0.7 REQUIRED)
find_package(Boost 1.74 REQUIRED COMPONENTS filesystem)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(embree 3 REQUIRED)
find_package(assimp 5 REQUIRED)
find_package(Threads REQUIRED)
find_package(octomap 1.9 REQUIRED)
# OMPL 1.5.2: no imported target, and OMPL_LIBRARIES also names Boost .so files whose -dev packages
# libompl-dev does not pull in (serialization, system); libompl.so itself needs only the runtimes.
find_package(ompl 1.5 REQUIRED)
find_library(MAVEX_OMPL_LIBRARY NAMES ompl PATHS ${OMPL_LIBRARY_DIR} NO_DEFAULT_PATH REQUIRED)
if(MAVEX_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  find_package(fcl 0.7 REQUIRED)
endif()

add_compile_options(-Wall -Wextra -Wpedantic)

# Sanitizer and fuzzing builds (scripts/setup.sh sanitize; tests/fuzz/README.md): a build folder
# of their own, since every library and plugin must be built alike. UBSan's vptr check is left
# out, and libFuzzer's coverage goes only into the parsers' sources (mavex_fuzzed_sources): with
# both everywhere, at -O1, a test run took 25 times as long as in Release; without, at -O2, 3.4.
option(MAVEX_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MAVEX_FUZZ "Also build the libFuzzer programs of tests/fuzz (clang; implies MAVEX_SANITIZE)" OFF)
set(MAVEX_SANITIZER_FLAGS "")
if(MAVEX_SANITIZE OR MAVEX_FUZZ)
  set(MAVEX_SANITIZER_FLAGS -fsanitize=address,undefined -fno-sanitize=vptr -fno-sanitize-recover=all
                            -fno-omit-frame-pointer)
  add_compile_options(${MAVEX_SANITIZER_FLAGS})
  add_link_options(-fsanitize=address,undefined)
endif()
if(MAVEX_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "MAVEX_FUZZ needs clang for libFuzzer: configure with CXX=clang++")
  endif()
endif()

include(cmake/MavexPlugin.cmake)
include(cmake/MavexInternal.cmake)

if(MAVEX_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

add_subdirectory(core)
add_subdirectory(sim)
add_subdirectory(experiments)
add_subdirectory(viewer)
add_subdirectory(app)
add_subdirectory(maps)
add_subdirectory(sensors)
add_subdirectory(vehicles)
add_subdirectory(plugins)
if(MAVEX_BUILD_TESTS)
  add_subdirectory(tests)
endif()

# CMake package for out-of-tree plugins: find_package(mavex) gives mavex::core and mavex_add_plugin().
include(CMakePackageConfigHelpers)
set(MAVEX_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/mavex)
install(EXPORT mavexTargets NAMESPACE mavex:: DESTINATION ${MAVEX_CMAKE_DIR})
set(MAVEX_PLUGIN_INSTALL_RELDIR ${CMAKE_INSTALL_LIBDIR}/${MAVEX_PLUGIN_SUBDIR})
configure_package_config_file(cmake/mavexConfig.cmake.in ${PROJECT_BINARY_DIR}/mavexConfig.cmake
  INSTALL_DESTINATION ${MAVEX_CMAKE_DIR} PATH_VARS MAVEX_PLUGIN_INSTALL_RELDIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/mavexConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/mavexConfig.cmake ${PROJECT_BINARY_DIR}/mavexConfigVersion.cmake
  cmake/MavexPlugin.cmake DESTINATION ${MAVEX_CMAKE_DIR})
