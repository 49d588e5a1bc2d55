# Probe libraries for the loader tests. They are built into this folder, never into the plugin
# folder and never installed, so no run ever finds them by accident.
function(mavex_add_probe name)
  add_library(${name} MODULE ${name}.cpp)
  target_link_libraries(${name} PRIVATE mavex_core)
  set_target_properties(${name} PROPERTIES PREFIX "lib" CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/${name})
endfunction()

set(probes probe_good probe_duplicate probe_wrong_api probe_wrong_build probe_no_register
  probe_not_plugin probe_register_throws probe_failing_selector probe_undefined_symbol)
foreach(probe IN LISTS probes)
  mavex_add_probe(${probe})
endforeach()

add_executable(registry_tests registry_test.cpp)
target_link_libraries(registry_tests PRIVATE mavex_core mavex_sim GTest::gtest_main GTest::gmock ${CMAKE_DL_LIBS})
add_dependencies(registry_tests ${probes})
target_compile_definitions(registry_tests PRIVATE MAVEX_PROBE_DIR="${CMAKE_CURRENT_BINARY_DIR}")
gtest_discover_tests(registry_tests PROPERTIES LABELS plugin)
