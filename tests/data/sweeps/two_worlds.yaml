# 2 worlds x 2 map backends x 3 seeds on the two small test worlds: the resume test of
# tests/integration/sweep_cli_test.cpp.
name: two_worlds
set:
  sensor.width_px: 160     # a little slower than the test configs' 64 x 48, so that a kill
  sensor.height_px: 120    # lands in the middle of the sweep
axes:
  world:
    two_rooms: {base: ../configs/two_rooms_run.yaml}
    pillar_room: {base: ../configs/pillar_room_run.yaml}
  map.type: [octree, block]
  seed: [1..3]
