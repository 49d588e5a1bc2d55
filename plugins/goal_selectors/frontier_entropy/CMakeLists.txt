# frontier_entropy: seed 001's goal selector (Dai et al. 2020), over a yaw-optimising utility.
mavex_algorithm(mavex_frontier_entropy SOURCES src/frontier_entropy.cpp LINK mavex_lattice)
mavex_add_plugin(mavex_frontier_entropy_selector SOURCES src/frontier_entropy_plugin.cpp LINK mavex_frontier_entropy)
mavex_unit_tests(frontier_entropy_tests SOURCES tests/frontier_entropy_test.cpp LINK mavex_frontier_entropy mavex_sparse_entropy)
