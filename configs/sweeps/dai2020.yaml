# Seed 001 (Dai et al. 2020) reproduced: its planner (frontier_entropy + sparse_entropy) and its
# baselines (nearest_frontier, nbvp) on its worlds, resolutions and protocol (DESIGN §8; Table I:
# 20 candidates, 36 x 10 rays, d_max 5 m, v_max 1.5 m/s, w_max 0.75 rad/s, R 0.5 m, 600 s caps),
# 10 seeds each. The powerplant's three speeds are in dai2020_powerplant.yaml.
#   mavex sweep configs/sweeps/dai2020.yaml --jobs 2 && mavex report runs/dai2020
name: dai2020
set:
  utilities.entropy.type: sparse_entropy   # used by frontier_entropy, built (and unused) for the others
axes:
  world:
    apartment_r0.1: {base: ../missions/apartment.yaml, set: {map.resolution_m: 0.1}}
    apartment_r0.4: {base: ../missions/apartment.yaml, set: {map.resolution_m: 0.4}}
    maze_r0.1: {base: ../missions/maze.yaml, set: {map.resolution_m: 0.1}}
    maze_r0.2: {base: ../missions/maze.yaml, set: {map.resolution_m: 0.2}}
  goal_selector.type: [frontier_entropy, nearest_frontier, nbvp]
  seed: [1..10]
