# Uses the example plugin by name once it is installed (see docs/writing-a-plugin.md).
seed: 7
vehicle: {type: multirotor, max_speed_mps: 1.5, max_yaw_rate_radps: 0.75, safety_radius_m: 0.3, body_radius_m: 0.2}
path_planner: {type: acme/straight_line, step_m: 0.05}
