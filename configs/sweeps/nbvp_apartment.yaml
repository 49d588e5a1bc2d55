# NBVP beside the frontier baseline in the seed-001 apartment at r = 0.4 and 0.2 m, 3 seeds each:
# the acceptance runs of the nbvp issue (>= 90 % explored within the 600 s cap, zero collisions)
# with planning time per iteration in one table.
#   mavex sweep configs/sweeps/nbvp_apartment.yaml --jobs 2 && mavex report runs/nbvp_apartment
name: nbvp_apartment
base: ../missions/apartment.yaml
axes:
  goal_selector.type: [nearest_frontier, nbvp]
  map.resolution_m: [0.4, 0.2]
  seed: [1..3]
