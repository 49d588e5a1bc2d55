# The multirotor vehicle with every parameter at its default (see vehicles/multirotor/README.md).
vehicle:
  type: multirotor
  max_speed_mps: 1.5
  max_yaw_rate_radps: 0.75
  safety_radius_m: 0.5
  body_radius_m: 0.2
