# Training world: an 11 m by 8 m room with free-standing partitions; every passage is at
# least 2 m wide.
bcnav_world: 1
name: train_partitions
description: "Room, 11 m x 8 m, with a straight and an L-shaped free-standing partition"
role: train
ceiling_height: 2.5

textures:
  cream_plaster: {kind: plaster,  colors: [[226, 214, 180], [204, 188, 148]], tile: 2.0, seed: 11}
  bw_checkers:   {kind: checkers, colors: [[34, 34, 34], [226, 226, 226]], tile: 1.0, seed: 12}
  red_brick:     {kind: bricks,   colors: [[152, 62, 42], [206, 200, 188]], tile: 1.0, seed: 3}
  orange_paint:  {kind: solid,    colors: [[214, 118, 44]]}
  grey_tiles:    {kind: tiles,    colors: [[104, 104, 100], [62, 62, 60]], tile: 2.0, seed: 13}
  white_plaster: {kind: plaster,  colors: [[232, 230, 224], [206, 204, 196]], tile: 3.0, seed: 2}

floor: grey_tiles
ceiling: white_plaster

walls:
  - {polygon: [[0, 0], [11, 0], [11, 8], [0, 8]], closed: true, height: 2.5, texture: cream_plaster}
  # A straight partition, free-standing, 2.5 m from the South and North walls.
  - {from: [3.5, 2.5], to: [3.5, 5.5], height: 2.5, texture: bw_checkers}
  # An L-shaped partition: both faces of a partition show the same texture.
  - {polygon: [[7.5, 2.5], [7.5, 5.5]], closed: false, height: 2.5, texture: red_brick}
  - {polygon: [[7.5, 5.5], [8.8, 5.5]], closed: false, height: 2.5, texture: orange_paint}

lights:
  ambient: [0.35, 0.35, 0.35]
  points:
    - {position: [2.75, 4.0, 2.35], intensity: 4.5}
    - {position: [8.25, 4.0, 2.35], intensity: 4.5}

spawns:
  - {x: 1.5, y: 4.0, yaw_deg: 0}
  - {x: 5.5, y: 4.0, yaw_deg: 90}
  - {x: 9.5, y: 2.0, yaw_deg: 180}
  - {x: 5.5, y: 1.2, yaw_deg: 0}
  - {x: 9.6, y: 7.0, yaw_deg: -90}
