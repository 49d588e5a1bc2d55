# The lattice library every lattice planner shares (no plugin glue): lattice keys, best-first
# search and shortcutting; seed 000's 4D state lattice with its swaths, the view-frustum tables
# and Alg. 1, Alg. 2 and the orienteering heuristic.
mavex_algorithm(mavex_lattice SOURCES src/state_cache.cpp src/state_lattice.cpp src/view_tables.cpp src/view_tables_io.cpp src/view_gain.cpp src/lattice_gain.cpp src/coverage.cpp src/orienteering.cpp src/travel_yaws.cpp LINK nlohmann_json::nlohmann_json)
# Seed 000's coverage path and its orienteering MIP with COIN-OR CBC (Debian coinor-libcbc-dev),
# apart: only lattice_coverage links CBC.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CBC REQUIRED IMPORTED_TARGET cbc)
mavex_algorithm(mavex_coverage_path SOURCES src/orienteering_mip.cpp src/coverage_path.cpp LINK mavex_lattice PkgConfig::CBC)
mavex_unit_tests(lattice_tests SOURCES tests/grid_search_test.cpp tests/state_lattice_test.cpp tests/view_tables_test.cpp tests/lattice_gain_test.cpp tests/coverage_test.cpp tests/orienteering_test.cpp tests/coverage_path_test.cpp tests/travel_yaws_test.cpp LINK mavex_lattice mavex_coverage_path)
