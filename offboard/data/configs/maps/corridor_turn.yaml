# A corridor 3 m wide with a right-angle turn (along x, then up y) under a 3 m ceiling (issue 18). ENU, metres.
version: 2
frame: ENU
ground: {z: 0.0}
bounds:
  extents: [0.0, 20.0, 0.0, 20.0, 0.0, 3.0]
obstacles:
- type: box
  min: [0.0, 3.0, 0.0]
  max: [17.0, 20.0, 3.0]
