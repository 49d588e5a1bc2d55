# Helpers for mavex's own plugin folders (not installed; out-of-tree plugins use MavexPlugin.cmake).

# mavex_algorithm(<target> SOURCES <files>... [LINK <libraries>...])
# The algorithm half of a shipped plugin: a static library of its sources with the folder's src/
# as its public include path and the plugins' hidden visibility, linked by the plugin glue
# (mavex_add_plugin) and by tests that need no loader.
function(mavex_algorithm target)
  cmake_parse_arguments(ARG "" "" "SOURCES;LINK" ${ARGN})
  add_library(${target} STATIC ${ARG_SOURCES})
  target_include_directories(${target} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(${target} PUBLIC mavex_core ${ARG_LINK})
  set_target_properties(${target} PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
endfunction()

# mavex_fuzzed_sources(<files>...)
# Sources of a parser that tests/fuzz drives: with MAVEX_FUZZ, compiled with libFuzzer's coverage
# (only these, so that the tests' missions in the same build run at the sanitizers' speed).
function(mavex_fuzzed_sources)
  if(MAVEX_FUZZ)
    set_property(SOURCE ${ARGN} APPEND PROPERTY COMPILE_OPTIONS -fsanitize=fuzzer-no-link)
  endif()
endfunction()

# mavex_unit_tests(<target> SOURCES <files>... LINK <libraries>...)
# A GoogleTest executable labelled `unit`, with the hand-built maps and test doubles of
# tests/support; nothing when MAVEX_BUILD_TESTS is off.
function(mavex_unit_tests target)
  if(NOT MAVEX_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(ARG "" "" "SOURCES;LINK" ${ARGN})
  add_executable(${target} ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE ${ARG_LINK} mavex_test_support GTest::gtest_main GTest::gmock)
  gtest_discover_tests(${target} PROPERTIES LABELS unit)
endfunction()
