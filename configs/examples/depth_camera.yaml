# The depth camera with the seed-001 apartment settings (DESIGN §8) and every parameter shown.
sensor:
  type: depth_camera
  width_px: 640
  height_px: 480
  hfov_deg: 90.0
  vfov_deg: 60.0
  min_range_m: 0.1
  range_m: 5.0
  rate_hz: 10.0
  offset_m: [0.0, 0.0, 0.0]
  pitch_deg: 0.0
  noise_stddev_per_m: 0.0
  dropout_probability: 0.0
  threads: 1
