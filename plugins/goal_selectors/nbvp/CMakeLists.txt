# nbvp: receding-horizon next-best-view planning (Bircher et al. 2016), the seed-001 baseline.
mavex_algorithm(mavex_nbvp SOURCES src/nbvp.cpp)
mavex_add_plugin(mavex_nbvp_selector SOURCES src/nbvp_plugin.cpp LINK mavex_nbvp mavex_nearest_frontier)
mavex_unit_tests(nbvp_tests SOURCES tests/nbvp_test.cpp LINK mavex_nbvp)
