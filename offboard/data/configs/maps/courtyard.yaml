# A courtyard 10 x 10 m (walls 6 m high, a 2.5 m gate in its front wall) under a 7 m roof; start inside, goal beyond its back wall (issue 18). ENU, metres.
version: 2
frame: ENU
ground: {z: 0.0}
bounds:
  extents: [-15.0, 15.0, -15.0, 20.0, 0.0, 7.0]
obstacles:
- type: box
  min: [-5, 4.85, 0.0]
  max: [5, 5.15, 6.0]
- type: box
  min: [-5.15, -5, 0.0]
  max: [-4.85, 5, 6.0]
- type: box
  min: [4.85, -5, 0.0]
  max: [5.15, 5, 6.0]
- type: box
  min: [-5, -5.15, 0.0]
  max: [-1.25, -4.85, 6.0]
- type: box
  min: [1.25, -5.15, 0.0]
  max: [5, -4.85, 6.0]
