# The frontier baseline over seeds, on the seed-001 worlds and protocol (DESIGN §8): the spread a
# planner comparison has to beat. Issue 8's frontier_entropy and issue 7's nbvp join as a
# goal_selector axis when they land.
#   mavex sweep configs/sweeps/nearest_frontier_seeds.yaml --jobs 2 && mavex report runs/nearest_frontier_seeds
name: nearest_frontier_seeds
axes:
  world:
    apartment: {base: ../missions/apartment.yaml}   # r = 0.1 m, cap 600 s
    maze: {base: ../missions/maze.yaml}             # r = 0.2 m, cap 600 s
  seed: [1..5]
