# Two 3 x 4 m rooms joined by a 1.6 m door, 2.5 m high: the mission tests' world (small enough
# for a closed-loop run in a few seconds at 0.2 m).
format: mav-worlds/v1
name: two_rooms
exploration_bounds_m: {min: [-3.2, -2.2, 0.0], max: [3.2, 2.2, 2.5]}
elements:
  - {id: floor, type: box, pose: [0.0, 0.0, -0.05, 0, 0, 0], size: [6.4, 4.4, 0.1]}
  - {id: ceiling, type: box, pose: [0.0, 0.0, 2.55, 0, 0, 0], size: [6.4, 4.4, 0.1]}
  - {id: wall_south, type: box, pose: [0.0, -2.1, 1.25, 0, 0, 0], size: [6.4, 0.2, 2.5]}
  - {id: wall_north, type: box, pose: [0.0, 2.1, 1.25, 0, 0, 0], size: [6.4, 0.2, 2.5]}
  - {id: wall_west, type: box, pose: [-3.1, 0.0, 1.25, 0, 0, 0], size: [0.2, 4.4, 2.5]}
  - {id: wall_east, type: box, pose: [3.1, 0.0, 1.25, 0, 0, 0], size: [0.2, 4.4, 2.5]}
  - {id: divider_south, type: box, pose: [0.0, -1.2, 1.25, 0, 0, 0], size: [0.2, 1.6, 2.5]}
  - {id: divider_north, type: box, pose: [0.0, 1.2, 1.25, 0, 0, 0], size: [0.2, 1.6, 2.5]}
  - {id: crate, type: box, pose: [1.8, 0.8, 0.4, 0, 0, 0.3], size: [0.8, 0.6, 0.8]}
