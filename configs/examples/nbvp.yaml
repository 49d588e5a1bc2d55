# The nbvp goal selector with every parameter at its default
# (plugins/goal_selectors/nbvp/README.md; the original's names in parentheses there).
goal_selector:
  type: nbvp
  extension_range_m: 1.0
  initial_iterations: 30
  cutoff_iterations: 200
  degressive_coeff: 0.5
  zero_gain_m3: 0.0
  gain_range_m: null     # the sensor's range
  overshoot_m: 0.5
  reuse_best_branch: true
  global_fallback: true  # a mavex addition (AEP): fly to the nearest frontier where the tree sees nothing
