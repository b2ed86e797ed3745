# Two walls 20 m tall across the way with a 2.5 m gap between them (issue 17's envelope scenes). ENU, metres.
version: 2
frame: ENU
ground: {z: 0.0}
obstacles:
  - {type: box, min: [-12.0, -0.15, 0.0], max: [-1.25, 0.15, 20.0]}
  - {type: box, min: [1.25, -0.15, 0.0], max: [12.0, 0.15, 20.0]}
