add_subdirectory(common)
add_subdirectory(block)
add_subdirectory(octree)
add_subdirectory(octomap)
