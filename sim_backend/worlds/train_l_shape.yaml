# Training world: an L-shaped room, 13 m by 12 m, with 5 m wide arms, a pillar and a crate.
bcnav_world: 1
name: train_l_shape
description: "L-shaped room, 13 m x 12 m, arms 5 m wide, one pillar and one crate"
role: train
ceiling_height: 2.5

textures:
  brown_brick:     {kind: bricks,  colors: [[110, 70, 50], [170, 160, 150]], tile: 1.0, seed: 21}
  teal_stripes:    {kind: stripes, colors: [[38, 128, 128], [214, 236, 230]], tile: 0.8, seed: 22}
  olive_plaster:   {kind: plaster, colors: [[150, 150, 90], [122, 122, 70]], tile: 2.0, seed: 23}
  pillar_concrete: {kind: noise,   colors: [[140, 136, 130], [100, 98, 94]], tile: 1.5, seed: 24}
  pine_crate:      {kind: planks,  colors: [[196, 156, 100]], tile: 0.8, seed: 25}
  grey_concrete:   {kind: noise,   colors: [[120, 120, 116], [160, 158, 152]], tile: 3.0, seed: 7}
  white_plaster:   {kind: plaster, colors: [[232, 230, 224], [206, 204, 196]], tile: 3.0, seed: 2}

floor: grey_concrete
ceiling: white_plaster

walls:
  # Outer walls of the long (East) arm.
  - {polygon: [[0, 0], [13, 0], [13, 5]], closed: false, height: 2.5, texture: brown_brick}
  # The inner corner.
  - {polygon: [[13, 5], [5, 5], [5, 12]], closed: false, height: 2.5, texture: teal_stripes}
  # Outer walls of the North arm.
  - {polygon: [[5, 12], [0, 12], [0, 0]], closed: false, height: 2.5, texture: olive_plaster}

cylinders:
  - {center: [2.5, 8.5], radius: 0.25, height: 2.5, texture: pillar_concrete}

boxes:
  - {center: [9.5, 2.5], size: [0.6, 0.6], yaw_deg: 0, height: 0.8, texture: pine_crate}

lights:
  ambient: [0.35, 0.35, 0.35]
  points:
    - {position: [2.5, 2.5, 2.35], intensity: 4.5}
    - {position: [9.0, 2.5, 2.35], intensity: 4.5}
    - {position: [2.5, 9.0, 2.35], intensity: 4.5}

spawns:
  - {x: 2.5, y: 2.5, yaw_deg: 0}
  - {x: 7.0, y: 2.5, yaw_deg: 0}
  - {x: 11.8, y: 2.5, yaw_deg: 180}
  - {x: 2.5, y: 6.0, yaw_deg: 90}
  - {x: 2.5, y: 10.8, yaw_deg: -90}
