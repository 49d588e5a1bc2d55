# The `mavex` program (DESIGN §4): the command line over the host libraries (sim, experiments,
# viewer); nothing links it.
add_executable(mavex src/main.cpp src/commands.cpp src/world_commands.cpp src/bench_commands.cpp src/bench_planning_commands.cpp src/experiment_commands.cpp src/view_command.cpp)
target_link_libraries(mavex PRIVATE mavex_core mavex_sim mavex_experiments mavex_viewer mavex_coverage_path CLI11::CLI11 nlohmann_json::nlohmann_json)
install(TARGETS mavex RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
