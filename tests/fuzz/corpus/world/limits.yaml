# Every number at the edge of its range (docs/world-format.md, "Ranges"): it loads.
bcnav_world: 1
name: limits
role: test
ceiling_height: 100
robot_radius: 10
textures:
  fine: {kind: checkers, colors: [[0, 0, 0], [255, 255, 255]], tile: 0.001, seed: 4294967295}
  huge: {kind: noise, colors: [[10, 20, 30], [200, 210, 220]], tile: 1000}
floor: fine
ceiling: huge
walls:
  - {polygon: [[-1000, -1000], [1000, -1000], [1000, 1000], [-1000, 1000]], height: 100, texture: fine}
  - {from: [0, 0], to: [0, 0.001], height: 0.001, texture: huge}
boxes:
  - {center: [-500, -500], size: [1000, 0.001], yaw_deg: 360, height: 100, texture: fine}
cylinders:
  - {center: [500, 500], radius: 500, height: 0.001, texture: huge}
lights:
  ambient: [10, 0, 10]
  points:
    - {position: [1000, -1000, 100], intensity: 10000, color: [10, 10, 0]}
    - {position: [0, 0, 0.001], intensity: 0.001, color: [0, 0, 0]}
spawns:
  - {x: -500, y: 500, yaw_deg: -360}
  - {x: 100, y: -300, yaw_deg: 359.5}
