# lattice_coverage: seed 000's coverage path (orienteering over sampled lattice states), a PathPlanner.
mavex_add_plugin(mavex_lattice_coverage_planner SOURCES src/lattice_coverage_plugin.cpp LINK mavex_coverage_path)
