# The lattice_info_gain utility (seed 000 Alg. 1) with every parameter at its default
# (plugins/utilities/lattice_info_gain/README.md). lattice_gain refers to it by its name here.
utilities:
  gain:
    type: lattice_info_gain
    fixed_height_m: null     # as the lattice's; null: the sampling band's floor
    max_incidence_deg: 60.0  # theta_max of the face tables
    min_face_pixels: 25.0    # p
    cache_dir: null          # $MAVEX_CACHE_DIR, else $XDG_CACHE_HOME/mavex, else ~/.cache/mavex; "": no cache
    method: tables           # brute_force: the definition by ray marching (a reference)
    learn_unobserved: true   # what a reached view still counts counts no more at its heading; false: Alg. 1 as published
