# The baselines of seed 001 (Dai et al. 2020) on its worlds, resolutions and protocol (DESIGN §8):
# apartment at r = 0.1 and 0.4 m, maze at 0.1 and 0.2 m, 600 s caps, 5 seeds. The seed-001
# planner (frontier_entropy) joins the goal_selector axis when it lands.
#   mavex sweep configs/sweeps/dai2020_baselines.yaml --jobs 2 && mavex report runs/dai2020_baselines
name: dai2020_baselines
axes:
  world:
    apartment_r0.1: {base: ../missions/apartment.yaml, set: {map.resolution_m: 0.1}}
    apartment_r0.4: {base: ../missions/apartment.yaml, set: {map.resolution_m: 0.4}}
    maze_r0.1: {base: ../missions/maze.yaml, set: {map.resolution_m: 0.1}}
    maze_r0.2: {base: ../missions/maze.yaml, set: {map.resolution_m: 0.2}}
  goal_selector.type: [nearest_frontier, nbvp]
  seed: [1..5]
