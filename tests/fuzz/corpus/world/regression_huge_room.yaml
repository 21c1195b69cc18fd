# Issue 15's segfault: `bcnav-world check` accepted this room, 1e20 m across, and
# `bcnav-world view` crashed in the camera's texture sampler. Now refused (coordinates
# are bounded to +-1000 m); tests/unit/world/test_world_bounds.cpp has it too.
bcnav_world: 1
name: base
role: train
textures:
  w: {kind: solid, colors: [[200, 100, 50]], tile: 1}
floor: w
ceiling: w
walls:
  - {polygon: [[0, 0], [1e20, 0], [1e20, 1e20], [0, 1e20]], texture: w}
spawns:
  - {x: 5e19, y: 5e19, yaw_deg: 0}
