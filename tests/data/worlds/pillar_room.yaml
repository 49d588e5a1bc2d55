# One 5 x 3 m room, 2.5 m high, with a pillar: the second small world of the sweep tests.
format: mav-worlds/v1
name: pillar_room
exploration_bounds_m: {min: [-2.7, -1.7, 0.0], max: [2.7, 1.7, 2.5]}
elements:
  - {id: floor, type: box, pose: [0.0, 0.0, -0.05, 0, 0, 0], size: [5.4, 3.4, 0.1]}
  - {id: ceiling, type: box, pose: [0.0, 0.0, 2.55, 0, 0, 0], size: [5.4, 3.4, 0.1]}
  - {id: wall_south, type: box, pose: [0.0, -1.6, 1.25, 0, 0, 0], size: [5.4, 0.2, 2.5]}
  - {id: wall_north, type: box, pose: [0.0, 1.6, 1.25, 0, 0, 0], size: [5.4, 0.2, 2.5]}
  - {id: wall_west, type: box, pose: [-2.6, 0.0, 1.25, 0, 0, 0], size: [0.2, 3.4, 2.5]}
  - {id: wall_east, type: box, pose: [2.6, 0.0, 1.25, 0, 0, 0], size: [0.2, 3.4, 2.5]}
  - {id: pillar, type: box, pose: [0.8, 0.0, 1.25, 0, 0, 0], size: [0.6, 0.6, 2.5]}
