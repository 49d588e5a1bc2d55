# lattice_info_gain: seed 000's Alg. 1 (a Utility) over the lattice library's view tables.
mavex_add_plugin(mavex_lattice_info_gain_utility SOURCES src/lattice_info_gain_plugin.cpp LINK mavex_lattice)
