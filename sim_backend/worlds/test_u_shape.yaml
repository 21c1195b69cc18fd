# Test world: a U-shaped room, 14 m by 11 m, arms 5 m wide. Every texture here (kind and
# colours) is new: no training world uses it.
bcnav_world: 1
name: test_u_shape
description: "U-shaped room, 14 m x 11 m, arms 5 m wide, with two pillars and a crate"
role: test
ceiling_height: 2.5

textures:
  yellow_brick:       {kind: bricks,   colors: [[198, 164, 70], [72, 66, 60]], tile: 1.0, seed: 41}
  purple_stripes:     {kind: stripes,  colors: [[112, 56, 136], [236, 208, 96]], tile: 0.7, seed: 42}
  pink_plaster:       {kind: plaster,  colors: [[222, 168, 172], [196, 136, 142]], tile: 2.0, seed: 43}
  steel:              {kind: noise,    colors: [[150, 160, 170], [96, 104, 114]], tile: 1.0, seed: 44}
  red_white_checkers: {kind: checkers, colors: [[190, 40, 40], [246, 240, 230]], tile: 0.5, seed: 45}
  walnut_planks:      {kind: planks,   colors: [[92, 58, 36], [44, 26, 14]], tile: 1.0, seed: 46}
  pale_blue_plaster:  {kind: plaster,  colors: [[200, 214, 232], [176, 192, 214]], tile: 3.0, seed: 47}

floor: walnut_planks
ceiling: pale_blue_plaster

walls:
  # The base of the U along the South, and the outer sides of the arms.
  - {polygon: [[0, 11], [0, 0], [14, 0], [14, 11]], closed: false, height: 2.5, texture: yellow_brick}
  # The ends of the arms.
  - {from: [14, 11], to: [9, 11], height: 2.5, texture: pink_plaster}
  - {from: [5, 11], to: [0, 11], height: 2.5, texture: pink_plaster}
  # The inside of the U.
  - {polygon: [[9, 11], [9, 5], [5, 5], [5, 11]], closed: false, height: 2.5, texture: purple_stripes}

cylinders:
  - {center: [2.5, 8.0], radius: 0.25, height: 2.5, texture: steel}
  - {center: [7.0, 2.5], radius: 0.3, height: 2.5, texture: steel}

boxes:
  - {center: [11.5, 8.0], size: [0.5, 0.5], yaw_deg: 30, height: 1.0, texture: red_white_checkers}

lights:
  ambient: [0.35, 0.35, 0.35]
  points:
    - {position: [2.5, 2.5, 2.35], intensity: 4.5}
    - {position: [11.5, 2.5, 2.35], intensity: 4.5}
    - {position: [2.5, 8.5, 2.35], intensity: 4.5}
    - {position: [11.5, 8.5, 2.35], intensity: 4.5}

spawns:
  - {x: 2.5, y: 2.5, yaw_deg: 0}
  - {x: 4.5, y: 2.5, yaw_deg: 0}
  - {x: 11.5, y: 2.5, yaw_deg: 90}
  - {x: 2.5, y: 6.0, yaw_deg: 90}
  - {x: 11.5, y: 10.0, yaw_deg: -90}
  - {x: 2.5, y: 10.0, yaw_deg: -90}
