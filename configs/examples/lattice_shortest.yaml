# The lattice_shortest path planner (seed 000's shortest lattice paths) with every parameter at its
# default (plugins/planners/lattice_shortest/README.md).
path_planner:
  type: lattice_shortest
  spacing_m: null           # the least multiple of map.resolution_m >= 0.2 m
  fixed_height_m: null      # null: levels through the sampling band
  vertical_moves: true
  max_move_angle_deg: null  # half the camera's horizontal field of view
  shift_voxels: null        # a blocked lattice point may move this many voxels in x, y (null: half the spacing)
  max_states: 1000000
  partial_max_gap_m: 1.5
