# frontier_tour: a global tour over the frontier clusters (after FUEL).
mavex_algorithm(mavex_frontier_tour SOURCES src/clusters.cpp src/frontier_tour.cpp LINK mavex_lattice mavex_nearest_frontier)
mavex_add_plugin(mavex_frontier_tour_selector SOURCES src/frontier_tour_plugin.cpp LINK mavex_frontier_tour)
mavex_unit_tests(frontier_tour_tests SOURCES tests/frontier_tour_test.cpp LINK mavex_frontier_tour)
