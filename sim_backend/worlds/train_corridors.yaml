# Training world: 2.5 m wide corridors around and between two blocks, 13 m by 10 m: a loop
# with a crossing corridor.
bcnav_world: 1
name: train_corridors
description: "Corridors, 2.5 m wide, looping around and between two blocks, 13 m x 10 m"
role: train
ceiling_height: 2.5

textures:
  cream_plaster: {kind: plaster,  colors: [[226, 214, 180], [204, 188, 148]], tile: 2.0, seed: 11}
  green_tiles:   {kind: tiles,    colors: [[78, 140, 96], [222, 222, 214]], tile: 1.0, seed: 6}
  bw_checkers:   {kind: checkers, colors: [[34, 34, 34], [226, 226, 226]], tile: 1.0, seed: 12}
  red_brick:     {kind: bricks,   colors: [[152, 62, 42], [206, 200, 188]], tile: 1.0, seed: 3}
  oak_planks:    {kind: planks,   colors: [[166, 118, 72], [92, 60, 34]], tile: 1.2, seed: 1}
  white_plaster: {kind: plaster,  colors: [[232, 230, 224], [206, 204, 196]], tile: 3.0, seed: 2}

floor: oak_planks
ceiling: white_plaster

walls:
  # Outer walls: brick along the South and North, plaster at the ends.
  - {from: [0, 0], to: [13, 0], height: 2.5, texture: red_brick}
  - {from: [13, 0], to: [13, 10], height: 2.5, texture: cream_plaster}
  - {from: [13, 10], to: [0, 10], height: 2.5, texture: red_brick}
  - {from: [0, 10], to: [0, 0], height: 2.5, texture: cream_plaster}
  # The two blocks the corridors run around.
  - {polygon: [[2.5, 2.5], [5.25, 2.5], [5.25, 7.5], [2.5, 7.5]], closed: true, height: 2.5, texture: green_tiles}
  - {polygon: [[7.75, 2.5], [10.5, 2.5], [10.5, 7.5], [7.75, 7.5]], closed: true, height: 2.5, texture: bw_checkers}

lights:
  ambient: [0.35, 0.35, 0.35]
  points:
    - {position: [1.25, 5.0, 2.35], intensity: 3.5}
    - {position: [6.5, 5.0, 2.35], intensity: 3.5}
    - {position: [11.75, 5.0, 2.35], intensity: 3.5}

spawns:
  - {x: 1.25, y: 5.0, yaw_deg: 90}
  - {x: 6.5, y: 5.0, yaw_deg: 90}
  - {x: 11.75, y: 5.0, yaw_deg: -90}
  - {x: 6.5, y: 1.25, yaw_deg: 0}
  - {x: 6.5, y: 8.75, yaw_deg: 180}
  - {x: 3.9, y: 1.25, yaw_deg: 180}
