# The lattice_gain goal selector (seed 000 §II-B) with every parameter at its default, the utility
# it reads and the planner of its lattice (plugins/goal_selectors/lattice_gain/README.md).
utilities:
  gain: {type: lattice_info_gain}
path_planner: {type: lattice_shortest}
goal_selector:
  type: lattice_gain
  spacing_m: null
  fixed_height_m: null
  vertical_moves: true
  max_move_angle_deg: null
  shift_voxels: null          # half the spacing in voxels
  utility: gain
  lambda_per_s: 0.1
  min_gain_fraction: 0.002
  min_frontier_voxels: null   # mission.min_frontier_voxels
  frontier_reach_m: null      # planning radius + 1 spacing
  max_states: 1000000
  max_evaluations: 64         # once one state is a candidate (a mavex bound on planning time)
  recorded_candidates: 20
  narrow_radius_m: null       # the body's clearance; searched when no frontier state is reachable at the planning radius (0: off)
