# Cross-plugin suites, loader probes and end-to-end tests. Unit tests live next to their code.
add_library(mavex_test_support STATIC support/grid_map.cpp)
target_include_directories(mavex_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(mavex_test_support PUBLIC mavex_core)

add_subdirectory(conformance)
add_subdirectory(plugins)
add_subdirectory(integration)
add_subdirectory(fuzz)
add_subdirectory(slurm)

# The layers: every include runs downward (scripts/check_layers.sh, docs/architecture.md).
add_test(NAME include_layers COMMAND ${PROJECT_SOURCE_DIR}/scripts/check_layers.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(include_layers PROPERTIES LABELS unit)
# The style: .clang-format's formatting, no source over 450 lines (scripts/check_style.sh).
add_test(NAME source_style COMMAND ${PROJECT_SOURCE_DIR}/scripts/check_style.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(source_style PROPERTIES LABELS unit)
# Runs killed at random moments leave nothing that claims more than it holds (docs/reliability.md);
# `scripts/chaos.sh build/bin/mavex 100` is the full campaign, this a short one.
add_test(NAME chaos_kills COMMAND ${PROJECT_SOURCE_DIR}/scripts/chaos.sh $<TARGET_FILE:mavex> 12 3.0 7)
set_tests_properties(chaos_kills PROPERTIES LABELS integration TIMEOUT 300)
