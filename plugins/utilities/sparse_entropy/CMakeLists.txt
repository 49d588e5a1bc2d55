# sparse_entropy: seed 001's 360-degree sparse entropy raycast and yaw window (a Utility).
mavex_algorithm(mavex_sparse_entropy SOURCES src/sparse_entropy.cpp)
mavex_add_plugin(mavex_sparse_entropy_utility SOURCES src/sparse_entropy_plugin.cpp LINK mavex_sparse_entropy)
mavex_unit_tests(sparse_entropy_tests SOURCES tests/sparse_entropy_test.cpp LINK mavex_sparse_entropy)
