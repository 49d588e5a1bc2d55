# lattice_shortest: seed 000's shortest lattice paths (a PathPlanner) over the lattice library.
mavex_add_plugin(mavex_lattice_shortest_planner SOURCES src/lattice_shortest_plugin.cpp LINK mavex_lattice)
