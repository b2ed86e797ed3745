# Every obstacle type of the map format (docs/OBSTACLES.md), for tests/control/golden_primitives.py:
# the law's commands, distances, meshes and the route grid on this map are recorded (golden.npz)
# and must stay bit-identical across refactors of where the primitives live.
version: 2
frame: ENU
ground: {z: 0.0}
bounds: [-30, 30, -30, 30, -1, 20]
obstacles:
- {type: cylinder, point: [6.0, 1.5, 0.0], axis: [0.0, 0.0, 1.0], radius: 0.4}
- {type: cylinder, point: [10.0, -2.0, 0.0], axis: [0.2, 0.1, 1.0], radius: 0.3}
- {type: sphere, center: [14.0, 2.0, 3.0], radius: 1.2}
- {type: plane, point: [0.0, 0.0, 9.0], normal: [0.0, 0.1, -1.0]}
- {type: box, center: [4.0, -2.5, 2.0], size: [2.0, 1.5, 4.0], yaw_deg: 20.0}
- {type: box, min: [8.0, 2.0, 0.0], max: [9.0, 4.0, 5.0], rounding: 0.2}
- {type: box, center: [12.0, -4.0, 3.0], size: [1.0, 1.0, 1.0], q_wxyz: [0.9238795, 0.3826834, 0.0, 0.0]}
- {type: capsule, a: [16.0, -1.0, 1.0], b: [17.0, 1.0, 4.0], radius: 0.35}
- {type: ellipsoid, center: [19.0, 3.0, 2.5], radii: [1.5, 0.8, 0.6], yaw_deg: 35.0}
- {type: ellipsoid, center: [7.0, 5.0, 6.0], radii: [1.0, 1.0, 0.5]}
