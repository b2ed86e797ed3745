# A pole 5 cm in radius (thinner than the on-board map's 0.2 m voxel) standing exactly on the straight
# line from the start to the goal (scenarios/thin_pole.yaml): what sensing does with what it can
# barely see (docs/SENSING.md). ENU, metres.
version: 2
frame: ENU
ground: {z: 0.0}
obstacles:
  - {type: cylinder, point: [0.0, 0.0, 0.0], axis: [0, 0, 1], radius: 0.05}
