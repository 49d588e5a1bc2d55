# zbuffer_coverage: seed 000's Alg. 2 (a marginal Utility) over the lattice library's view tables.
mavex_add_plugin(mavex_zbuffer_coverage_utility SOURCES src/zbuffer_coverage_plugin.cpp LINK mavex_lattice)
