# libmavex_core, the plugin SDK: interfaces, value types, strict config reader, plugin loader.
configure_file(include/mavex/core/version.h.in ${CMAKE_CURRENT_BINARY_DIR}/include/mavex/core/version.h @ONLY)
# The source id (cmake/SourceId.cmake), recomputed at every build; only version.cpp includes it.
set(MAVEX_SOURCE_ID_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/mavex_source_id.h)
add_custom_target(mavex_source_id
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${MAVEX_SOURCE_ID_HEADER} -P ${PROJECT_SOURCE_DIR}/cmake/SourceId.cmake
  BYPRODUCTS ${MAVEX_SOURCE_ID_HEADER}
  COMMENT "mavex source id"
  VERBATIM)

add_library(mavex_core SHARED
  src/config.cpp
  src/context.cpp
  src/errors.cpp
  src/interfaces.cpp
  src/postconditions.cpp
  src/registry.cpp
  src/sphere_flood.cpp
  src/elf_check.cpp
  src/octomap_format.cpp
  src/parallel.cpp
  src/stop_condition.cpp
  src/types.cpp
  src/vehicle.cpp
  src/version.cpp)
add_library(mavex::core ALIAS mavex_core)
mavex_fuzzed_sources(src/config.cpp src/octomap_format.cpp)  # tests/fuzz
set_target_properties(mavex_core PROPERTIES
  EXPORT_NAME core
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(mavex_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(mavex_core PUBLIC Eigen3::Eigen yaml-cpp Boost::headers Boost::filesystem ${CMAKE_DL_LIBS})
target_compile_features(mavex_core PUBLIC cxx_std_17)
add_dependencies(mavex_core mavex_source_id)
set_source_files_properties(src/version.cpp PROPERTIES INCLUDE_DIRECTORIES ${CMAKE_CURRENT_BINARY_DIR}/generated OBJECT_DEPENDS ${MAVEX_SOURCE_ID_HEADER})
if(MAVEX_SANITIZE OR MAVEX_FUZZ)
  target_compile_definitions(mavex_core PRIVATE MAVEX_KEEP_PLUGINS_LOADED)  # src/registry.cpp
endif()
target_compile_definitions(mavex_core PRIVATE
  MAVEX_PLUGIN_SUBDIR="${MAVEX_PLUGIN_SUBDIR}"
  MAVEX_BUILD_LIB_DIR="${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}"
  MAVEX_INSTALL_PLUGIN_DIR="${MAVEX_INSTALL_PLUGIN_DIR}")

install(TARGETS mavex_core EXPORT mavexTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/ ${CMAKE_CURRENT_BINARY_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  FILES_MATCHING PATTERN "*.h")

if(MAVEX_BUILD_TESTS)
  add_subdirectory(tests)
endif()
