mavex_algorithm(mavex_summary_octree SOURCES src/summary_octree.cpp LINK mavex_map_common)

mavex_add_plugin(mavex_octree_map SOURCES src/octree_map_plugin.cpp LINK mavex_summary_octree)
