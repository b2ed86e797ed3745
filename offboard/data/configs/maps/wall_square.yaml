# A wall 8 m wide and 4 m tall square across the way (issue 17's envelope scenes). ENU, metres.
version: 2
frame: ENU
ground: {z: 0.0}
obstacles:
  - {type: box, min: [-4.0, -0.15, 0.0], max: [4.0, 0.15, 4.0]}
