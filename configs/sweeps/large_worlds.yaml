# Exploration beyond the seed worlds (issue 20): the shipped large worlds, every frontier planner
# (frontier_tour beside frontier_entropy, and the baselines), 3 seeds: 48 runs.
# office_larics: 36 x 26 m walls only, open top, cap 1200 s; its map clears empty pixels (DESIGN §7).
# powerplant: 33 x 31 x 26 m at 1.5 m/s, cap 1000 s; its map clears empty pixels too: in its 26 m tall
#   enclosure a 7 m camera sees nothing upwards, and the sky over the plant (z 17-26 m, 42 % of the
#   explorable set) stayed unknown for every planner (70.6 % at best). forest_tare: 145 x 150 m outdoors, cap 1800 s.
# mine_edgar: ~2,100 m of ceiling-less tunnels judged by the enclosed set, cap 2800 s (its config).
#   mavex sweep configs/sweeps/large_worlds.yaml --jobs 2 && mavex report runs/large_worlds
name: large_worlds
set:
  utilities.entropy.type: sparse_entropy   # used by frontier_entropy, built (and unused) for the others
axes:
  world:
    office_larics: {base: ../missions/office_larics.yaml, set: {map.clear_invalid_to_max_range: true}}
    powerplant: {base: ../missions/powerplant.yaml, set: {vehicle.max_speed_mps: 1.5, map.clear_invalid_to_max_range: true}}
    forest_tare: {base: ../missions/forest_tare.yaml, set: {mission.max_time_s: 1800.0}}
    mine_edgar: {base: ../missions/mine_edgar.yaml}
  goal_selector.type: [frontier_entropy, frontier_tour, nearest_frontier, nbvp]
  seed: [1..3]
