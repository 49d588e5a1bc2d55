# The nearest_frontier goal selector with every parameter at its default
# (plugins/goal_selectors/nearest_frontier/README.md).
goal_selector:
  type: nearest_frontier
  max_plans: 4
  targets_per_block: 8
  lattice_step_m: 0.25
  reach_m: 3.0
  max_elevation_deg: 22.0
  wavefront_fallback: true
