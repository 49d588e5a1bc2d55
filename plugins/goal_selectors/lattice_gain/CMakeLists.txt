# lattice_gain: seed 000's goal selection (a GoalSelector) over the lattice library.
mavex_add_plugin(mavex_lattice_gain_selector SOURCES src/lattice_gain_plugin.cpp LINK mavex_lattice)
