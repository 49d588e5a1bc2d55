# The zbuffer_coverage utility (seed 000 Alg. 2) with every parameter at its default
# (plugins/utilities/zbuffer_coverage/README.md). The table keys are lattice_info_gain's: keep
# them equal and both read one cache file. Its map must record observed faces (octree, block).
utilities:
  coverage:
    type: zbuffer_coverage
    fixed_height_m: null     # as the lattice's; null: the sampling band's floor
    max_incidence_deg: 60.0  # theta_max of the face tables
    min_face_pixels: 25.0    # p
    cache_dir: null          # $MAVEX_CACHE_DIR, else $XDG_CACHE_HOME/mavex, else ~/.cache/mavex; "": no cache
    method: tables           # brute_force: the definition by a z-buffer with true depths (a reference)
