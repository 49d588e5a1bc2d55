# The frontier_entropy goal selector with every parameter at its default, and the utility it uses
# (plugins/goal_selectors/frontier_entropy/README.md).
utilities:
  entropy: {type: sparse_entropy}
goal_selector:
  type: frontier_entropy
  candidates: 20
  min_frontier_voxels: null   # mission.min_frontier_voxels
  utility: entropy
  plan_only_possible_winners: true
  optimise_path_yaws: true
  trade_yaw_for_time: false   # true: the goal's yaw maximises entropy over travel time (a mavex option)
  min_turn_deg: null   # half the camera's horizontal field of view
  min_entropy_bits: 0.0   # > 0: frontier candidates seeing less entropy are given up (a mavex option)
