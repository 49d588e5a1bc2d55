# Seed 001's powerplant experiment: its planner at r = 0.2 m with v_max 0.7, 1.5 and 2.5 m/s,
# d_max 7 m, 1000 s cap (DESIGN §8); explored volume over time per speed is its figure.
# Three seeds (a 1000 s flight takes 2-3 minutes here); more with seed: [1..5].
#   mavex sweep configs/sweeps/dai2020_powerplant.yaml --jobs 2 && mavex report runs/dai2020_powerplant
name: dai2020_powerplant
base: ../missions/powerplant.yaml
set:
  utilities.entropy.type: sparse_entropy
  goal_selector.type: frontier_entropy
axes:
  vehicle.max_speed_mps: [0.7, 1.5, 2.5]
  seed: [1..3]
