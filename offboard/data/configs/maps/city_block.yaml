# A city block: four buildings (10-12 m) under a 9 m limit (no way over), the streets between them walled off (8 m) but for a 2.5 m door and a 6 x 4 m gate (issue 18). ENU, metres.
version: 2
frame: ENU
ground: {z: 0.0}
bounds:
  extents: [-30.0, 30.0, -30.0, 30.0, 0.0, 9.0]
obstacles:
- type: box
  center: [-10, -10, 6.0]
  size: [14, 14, 12]
- type: box
  center: [10, -10, 5.0]
  size: [14, 14, 10]
- type: box
  center: [-10, 10, 5.5]
  size: [14, 14, 11]
- type: box
  center: [10, 10, 6.0]
  size: [14, 14, 12]
- type: box
  min: [-17, -0.2, 0.0]
  max: [-3, 0.2, 8.0]
- type: box
  min: [3, -0.2, 0.0]
  max: [17, 0.2, 8.0]
- type: box
  min: [-0.2, -17, 0.0]
  max: [0.2, -1.25, 8.0]
- type: box
  min: [-0.2, 1.25, 0.0]
  max: [0.2, 17, 8.0]
- type: box
  min: [-3.0, -0.2, 4.0]
  max: [3.0, 0.2, 8.0]
