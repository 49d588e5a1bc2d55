# The octomap map backend with every parameter at its default (see maps/octomap/README.md).
map:
  type: octomap
  resolution_m: 0.1
  log_odds_hit: 0.85
  log_odds_miss: -0.4
  log_odds_min: -2.0
  log_odds_max: 3.5
  surface_thickness_m: null
  surface_normal_thickness_m: null
  clear_invalid_to_max_range: false
