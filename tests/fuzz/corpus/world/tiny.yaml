bcnav_world: 1
name: tiny
role: train
textures:
  wall: {kind: solid, colors: [[200, 50, 50]]}
  ground: {kind: checkers, colors: [[0, 0, 0], [255, 255, 255]]}
floor: ground
ceiling: wall
walls:
  - {polygon: [[0, 0], [4, 0], [4, 4], [0, 4]], texture: wall}
spawns:
  - {x: 2, y: 2, yaw_deg: 90}
