# A roofed U (a cave, walls 4 m, roof at 3 m) open toward the start, the goal behind its closed end, under a 5 m limit: no way over (issue 18). ENU, metres.
version: 2
frame: ENU
ground: {z: 0.0}
bounds: {extents: [-15.0, 15.0, -10.0, 20.0, 0.0, 5.0]}
obstacles:
- type: box
  min: [-3.15, 0, 0.0]
  max: [-2.85, 8, 4.0]
- type: box
  min: [2.85, 0, 0.0]
  max: [3.15, 8, 4.0]
- type: box
  min: [-3, 7.85, 0.0]
  max: [3, 8.15, 4.0]
- type: box
  min: [-3.15, 0.0, 3.0]
  max: [3.15, 8.15, 3.3]
