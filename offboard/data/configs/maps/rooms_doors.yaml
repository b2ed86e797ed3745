# Three rooms in a row (30 x 10 m, 3 m ceiling) joined by 2 m doors on opposite sides (issue 18). ENU, metres.
version: 2
frame: ENU
ground: {z: 0.0}
bounds:
  extents: [0.0, 30.0, -5.0, 5.0, 0.0, 3.0]
obstacles:
- type: box
  min: [9.85, -5, 0.0]
  max: [10.15, 2.0, 3.0]
- type: box
  min: [19.85, -2.0, 0.0]
  max: [20.15, 5, 3.0]
