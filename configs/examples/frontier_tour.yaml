# The frontier_tour goal selector with every parameter at its default
# (plugins/goal_selectors/frontier_tour/README.md).
goal_selector:
  type: frontier_tour
  max_plans: 4
  max_view_distance_m: 3.0
  ring_points: 16
  viewpoints_per_cluster: 3
  refine_clusters: 3
  max_voxels_checked: 32
  cluster_size_m: 2.0
  max_tour_clusters: 100
  wavefront_max_nodes: 20000
  lattice_step_m: 0.25
  min_cluster_fraction: 0.1
  sight: unoccluded
  spread_turns: false
