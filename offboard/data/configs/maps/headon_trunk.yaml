# One trunk (r 0.35 m) standing exactly on the straight line from the start to the goal. ENU, metres.
version: 2
frame: ENU
ground: {z: 0.0}
obstacles:
  - {type: cylinder, point: [0.0, 0.0, 0.0], axis: [0, 0, 1], radius: 0.35}
