# Issue 21's walled worlds with no map (docs/SENSING.md): the methods study's walled worlds, the
# city block and RotorPy's double pillar (the scenarios' maps, starts and goals), flown by the
# companion on its defaults on what the planar range sensor or the depth camera sees, through the
# bundled simulator (PX4 SIH's quadrotor with its EKF2-like estimator errors, lockstep, 100 Hz).
# 8 worlds x 2 sensors = 16 flights. Rows: docs/studies/sensing/sensing_walls*.parquet.
version: 1
name: walls_s34a
runner: mavlink
scenes:
  - {map: ../maps/u_trap.yaml, name: u_trap, start: [0.0, -4.0, 1.5], goal: [0.0, 12.0, 1.5]}
  - {map: ../maps/courtyard.yaml, name: courtyard, start: [0.0, 2.0, 1.5], goal: [0.0, 12.0, 1.5]}
  - {map: ../maps/rooms_doors.yaml, name: rooms_doors, start: [4.0, 0.0, 1.5], goal: [26.0, 0.0, 1.5]}
  - {map: ../maps/corridor_turn.yaml, name: corridor_turn, start: [2.0, 1.5, 1.5], goal: [18.5, 18.0, 1.5]}
  - {map: ../maps/city_block.yaml, name: city_block, start: [-25.0, -2.0, 2.0], goal: [25.0, 22.0, 2.0]}
  - {map: ../worlds/double_pillar.json, name: double_pillar, start: [0.0, -4.0, 1.5], goal: [0.0, 4.0, 1.5]}
  - {map: ../maps/wall_gap.yaml, name: wall_gap, start: [0.0, -6.0, 1.5], goal: [0.0, 6.0, 1.5]}
  - {map: ../maps/wall_square.yaml, name: wall_square, start: [0.0, -8.0, 1.5], goal: [0.0, 4.0, 1.5]}
vehicles: [px4_sih_quadx]
gains: {file: ../gains/sih_rate.yaml}
sensing:
  sense: [range, depth]
disturbances:
  estimator: {estimator: px4_sih}
runner_options:
  t_max_s: 120
  rate_hz: 100
  pos_tol_m: 0.5
  vel_tol_mps: 0.5
  airborne: true
