# The three map backends (DESIGN §2) under the same planner, worlds and seeds: octree and block
# share their semantics (the same map, so the same flight), octomap is the interop anchor. The
# table compares planning time per iteration and wall time; the curves should coincide for octree
# and block.
#   mavex sweep configs/sweeps/map_backends.yaml --jobs 2 && mavex report runs/map_backends
name: map_backends
axes:
  world:
    apartment: {base: ../missions/apartment.yaml}   # r = 0.1 m
    maze: {base: ../missions/maze.yaml}             # r = 0.2 m
  map.type: [octree, block, octomap]
  seed: [1..3]
