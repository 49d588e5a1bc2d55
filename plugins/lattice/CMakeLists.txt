# The lattice library every lattice planner shares (no plugin glue): lattice keys, best-first
# search and shortcutting; seed 000's 4D state lattice with its swaths, the view-frustum tables
# and Alg. 1.
mavex_algorithm(mavex_lattice SOURCES src/state_cache.cpp src/state_lattice.cpp src/view_tables.cpp src/lattice_gain.cpp src/coverage.cpp src/orienteering.cpp src/coverage_path.cpp)
mavex_unit_tests(lattice_tests SOURCES tests/grid_search_test.cpp tests/state_lattice_test.cpp tests/view_tables_test.cpp tests/lattice_gain_test.cpp tests/coverage_test.cpp tests/orienteering_test.cpp tests/coverage_path_test.cpp LINK mavex_lattice)
