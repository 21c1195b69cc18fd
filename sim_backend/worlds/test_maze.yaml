# Test world: a maze of 3 m cells, 5 by 4 cells (15 m by 12 m), with dead ends. Every
# texture here (kind and colours) is new: no training world uses it.
bcnav_world: 1
name: test_maze
description: "Maze of 3 m wide corridors on a 3 m grid, 15 m x 12 m"
role: test
ceiling_height: 2.5

textures:
  yellow_brick:      {kind: bricks,  colors: [[198, 164, 70], [72, 66, 60]], tile: 1.0, seed: 41}
  magenta_tiles:     {kind: tiles,   colors: [[180, 60, 120], [240, 230, 235]], tile: 1.0, seed: 61}
  navy_paint:        {kind: solid,   colors: [[40, 50, 110]]}
  purple_stripes:    {kind: stripes, colors: [[112, 56, 136], [236, 208, 96]], tile: 0.7, seed: 42}
  sand:              {kind: noise,   colors: [[200, 180, 140], [168, 146, 108]], tile: 2.0, seed: 62}
  pale_blue_plaster: {kind: plaster, colors: [[200, 214, 232], [176, 192, 214]], tile: 3.0, seed: 47}

floor: sand
ceiling: pale_blue_plaster

walls:
  - {polygon: [[0, 0], [15, 0], [15, 12], [0, 12]], closed: true, height: 2.5, texture: yellow_brick}
  # Inner walls on the 3 m grid.
  - {polygon: [[6, 3], [6, 6], [9, 6], [9, 12]], closed: false, height: 2.5, texture: magenta_tiles}
  - {polygon: [[0, 6], [3, 6], [3, 9], [6, 9]], closed: false, height: 2.5, texture: navy_paint}
  - {polygon: [[9, 0], [9, 3], [12, 3]], closed: false, height: 2.5, texture: purple_stripes}
  - {polygon: [[9, 6], [12, 6], [12, 9]], closed: false, height: 2.5, texture: navy_paint}
  - {from: [0, 3], to: [3, 3], height: 2.5, texture: magenta_tiles}

lights:
  ambient: [0.35, 0.35, 0.35]
  points:
    - {position: [4.5, 4.5, 2.35], intensity: 4.0}
    - {position: [10.5, 4.5, 2.35], intensity: 4.0}
    - {position: [4.5, 10.5, 2.35], intensity: 4.0}
    - {position: [13.5, 10.5, 2.35], intensity: 4.0}

spawns:
  - {x: 1.5, y: 1.5, yaw_deg: 0}
  - {x: 7.5, y: 1.5, yaw_deg: 180}
  - {x: 13.5, y: 1.5, yaw_deg: 90}
  - {x: 4.5, y: 4.5, yaw_deg: 90}
  - {x: 10.5, y: 7.5, yaw_deg: -90}
  - {x: 1.5, y: 10.5, yaw_deg: 0}
  - {x: 13.5, y: 10.5, yaw_deg: 180}
