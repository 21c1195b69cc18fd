# Test world: a 12 m by 10 m room with boxes and a pillar. Every texture here (kind and
# colours) is new: no training world uses it.
bcnav_world: 1
name: test_boxes_room
description: "Room, 12 m x 10 m, with four boxes of different sizes and heights and a pillar"
role: test
ceiling_height: 2.5

textures:
  terrazzo:           {kind: noise,    colors: [[176, 150, 120], [86, 66, 56]], tile: 1.2, seed: 51}
  hazard_stripes:     {kind: stripes,  colors: [[230, 140, 30], [30, 30, 36]], tile: 0.5, seed: 52}
  cyan_paint:         {kind: solid,    colors: [[60, 180, 200]]}
  red_white_checkers: {kind: checkers, colors: [[190, 40, 40], [246, 240, 230]], tile: 0.5, seed: 45}
  lime_tiles:         {kind: tiles,    colors: [[150, 200, 60], [60, 70, 40]], tile: 0.8, seed: 53}
  steel:              {kind: noise,    colors: [[150, 160, 170], [96, 104, 114]], tile: 1.0, seed: 44}
  marble_tiles:       {kind: tiles,    colors: [[232, 232, 236], [70, 70, 80], [52, 58, 84]], tile: 2.4, seed: 54}
  mint_plaster:       {kind: plaster,  colors: [[208, 232, 214]], tile: 3.0, seed: 55}

floor: marble_tiles
ceiling: mint_plaster

walls:
  - {polygon: [[0, 0], [12, 0], [12, 10]], closed: false, height: 2.5, texture: terrazzo}
  - {polygon: [[12, 10], [0, 10], [0, 0]], closed: false, height: 2.5, texture: hazard_stripes}

boxes:
  - {center: [3.0, 3.0], size: [1.2, 0.8], yaw_deg: 0, height: 0.9, texture: cyan_paint}
  - {center: [9.0, 3.0], size: [1.0, 1.0], yaw_deg: 45, height: 1.2, texture: red_white_checkers}
  - {center: [6.0, 6.5], size: [1.6, 0.6], yaw_deg: -20, height: 0.7, texture: lime_tiles}
  - {center: [2.5, 7.5], size: [0.8, 0.8], yaw_deg: 0, height: 0.5, texture: red_white_checkers}

cylinders:
  - {center: [9.5, 7.5], radius: 0.3, height: 2.5, texture: steel}

lights:
  ambient: [0.35, 0.35, 0.35]
  points:
    - {position: [3.0, 2.5, 2.35], intensity: 4.0}
    - {position: [9.0, 2.5, 2.35], intensity: 4.0}
    - {position: [3.0, 7.5, 2.35], intensity: 4.0}
    - {position: [9.0, 7.5, 2.35], intensity: 4.0}

spawns:
  - {x: 6.0, y: 3.0, yaw_deg: 0}
  - {x: 1.2, y: 1.2, yaw_deg: 45}
  - {x: 10.8, y: 1.2, yaw_deg: 135}
  - {x: 6.0, y: 9.0, yaw_deg: -90}
  - {x: 1.2, y: 5.2, yaw_deg: 0}
  - {x: 10.8, y: 5.5, yaw_deg: 180}
