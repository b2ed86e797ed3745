# A wall 5 cm thick, 8 m long and 4 m high whose end faces the start: the straight line from the start
# to the goal runs into its edge and along it (scenarios/edge_on_wall.yaml); a sensor looking along
# it sees a 5 cm sliver (docs/SENSING.md). ENU, metres.
version: 2
frame: ENU
ground: {z: 0.0}
obstacles:
  - {type: box, min: [-4.0, -0.025, 0.0], max: [4.0, 0.025, 4.0]}
