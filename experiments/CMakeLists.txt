# libmavex_experiments: sweeps (manifests, the process pool, job files for GNU parallel and
# Slurm) and reports (tables, plot data; plots drawn by scripts/plot_report.py with matplotlib).
add_library(mavex_experiments STATIC src/sweep.cpp src/run_state.cpp src/runner.cpp src/collect.cpp src/plot_data.cpp src/report.cpp src/topdown.cpp)
mavex_fuzzed_sources(src/sweep.cpp)  # tests/fuzz
target_include_directories(mavex_experiments PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mavex_experiments PUBLIC mavex_core nlohmann_json::nlohmann_json PRIVATE mavex_sim octomap)
target_compile_definitions(mavex_experiments PRIVATE
  MAVEX_SOURCE_PLOT_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/scripts/plot_report.py")

install(PROGRAMS scripts/plot_report.py DESTINATION ${CMAKE_INSTALL_DATADIR}/mavex)

if(MAVEX_BUILD_TESTS)
  add_executable(experiments_tests tests/sweep_test.cpp tests/report_test.cpp)
  target_link_libraries(experiments_tests PRIVATE mavex_experiments GTest::gtest_main GTest::gmock octomap)
  gtest_discover_tests(experiments_tests PROPERTIES LABELS unit)
endif()
