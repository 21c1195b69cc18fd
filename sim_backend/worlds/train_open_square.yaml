# Training world: an open square room, 6 m by 6 m, a different wall texture on each side so
# that the allocentric directions look different (paper Figure 6).
bcnav_world: 1
name: train_open_square
description: "Open square room, 6 m x 6 m, one texture per wall"
role: train
ceiling_height: 2.5

textures:
  red_brick:     {kind: bricks,  colors: [[152, 62, 42], [206, 200, 188]], tile: 1.0, seed: 3}
  green_tiles:   {kind: tiles,   colors: [[78, 140, 96], [222, 222, 214]], tile: 1.0, seed: 6}
  blue_stripes:  {kind: stripes, colors: [[52, 86, 150], [226, 228, 236]], tile: 0.6, seed: 5}
  beige_plaster: {kind: plaster, colors: [[214, 196, 160], [186, 164, 124]], tile: 2.5, seed: 4}
  oak_planks:    {kind: planks,  colors: [[166, 118, 72], [92, 60, 34]], tile: 1.2, seed: 1}
  white_plaster: {kind: plaster, colors: [[232, 230, 224], [206, 204, 196]], tile: 3.0, seed: 2}

floor: oak_planks
ceiling: white_plaster

walls:
  - {from: [0, 0], to: [6, 0], height: 2.5, texture: red_brick}      # South
  - {from: [6, 0], to: [6, 6], height: 2.5, texture: green_tiles}    # East
  - {from: [6, 6], to: [0, 6], height: 2.5, texture: blue_stripes}   # North
  - {from: [0, 6], to: [0, 0], height: 2.5, texture: beige_plaster}  # West

lights:
  ambient: [0.35, 0.35, 0.35]
  points:
    - {position: [3.0, 3.0, 2.35], intensity: 5.0, color: [1.0, 0.97, 0.92]}

spawns:
  - {x: 3.0, y: 3.0, yaw_deg: 0}
  - {x: 1.5, y: 1.5, yaw_deg: 45}
  - {x: 4.5, y: 1.5, yaw_deg: 135}
  - {x: 4.5, y: 4.5, yaw_deg: -135}
  - {x: 1.5, y: 4.5, yaw_deg: -45}
