# Training world: a 12 m by 12 m hall with five pillars and four crates of different heights.
bcnav_world: 1
name: train_pillars
description: "Hall, 12 m x 12 m, five pillars and four crates"
role: train
ceiling_height: 2.5

textures:
  beige_plaster:   {kind: plaster, colors: [[214, 196, 160], [186, 164, 124]], tile: 2.5, seed: 4}
  blue_stripes:    {kind: stripes, colors: [[52, 86, 150], [226, 228, 236]], tile: 0.6, seed: 5}
  pillar_concrete: {kind: noise,   colors: [[140, 136, 130], [100, 98, 94]], tile: 1.5, seed: 24}
  red_brick:       {kind: bricks,  colors: [[152, 62, 42], [206, 200, 188]], tile: 1.0, seed: 3}
  pine_crate:      {kind: planks,  colors: [[196, 156, 100]], tile: 0.8, seed: 25}
  green_tiles:     {kind: tiles,   colors: [[78, 140, 96], [222, 222, 214]], tile: 1.0, seed: 6}
  slate_tiles:     {kind: tiles,   colors: [[70, 76, 84], [40, 42, 46]], tile: 2.0, seed: 31}
  white_plaster:   {kind: plaster, colors: [[232, 230, 224], [206, 204, 196]], tile: 3.0, seed: 2}

floor: slate_tiles
ceiling: white_plaster

walls:
  - {polygon: [[0, 0], [12, 0], [12, 12]], closed: false, height: 2.5, texture: beige_plaster}
  - {polygon: [[12, 12], [0, 12], [0, 0]], closed: false, height: 2.5, texture: blue_stripes}

cylinders:
  - {center: [3, 3], radius: 0.3, height: 2.5, texture: pillar_concrete}
  - {center: [9, 3], radius: 0.3, height: 2.5, texture: red_brick}
  - {center: [3, 9], radius: 0.3, height: 2.5, texture: red_brick}
  - {center: [9, 9], radius: 0.3, height: 2.5, texture: pillar_concrete}
  - {center: [6, 6], radius: 0.4, height: 2.5, texture: green_tiles}

boxes:
  - {center: [6.0, 2.5], size: [1.0, 0.6], yaw_deg: 0, height: 0.8, texture: pine_crate}
  - {center: [9.5, 6.0], size: [1.0, 0.6], yaw_deg: 90, height: 1.2, texture: green_tiles}
  - {center: [6.0, 9.5], size: [1.0, 0.6], yaw_deg: 0, height: 0.6, texture: pine_crate}
  - {center: [2.5, 6.0], size: [1.0, 0.6], yaw_deg: 90, height: 1.0, texture: red_brick}

lights:
  ambient: [0.35, 0.35, 0.35]
  points:
    - {position: [4.5, 4.5, 2.35], intensity: 4.0}
    - {position: [7.5, 4.5, 2.35], intensity: 4.0}
    - {position: [4.5, 7.5, 2.35], intensity: 4.0}
    - {position: [7.5, 7.5, 2.35], intensity: 4.0}

spawns:
  - {x: 1.2, y: 1.2, yaw_deg: 45}
  - {x: 4.5, y: 4.5, yaw_deg: 45}
  - {x: 7.5, y: 7.5, yaw_deg: -135}
  - {x: 10.8, y: 1.2, yaw_deg: 135}
  - {x: 1.2, y: 10.8, yaw_deg: -45}
  - {x: 7.5, y: 4.5, yaw_deg: 0}
