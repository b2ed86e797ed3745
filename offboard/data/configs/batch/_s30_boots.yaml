# Issue 21's study with EKF2's heading across boots (docs/SIMULATOR.md, `px4_sih_boots`): the same
# 100 seeded forests, no map, on the planar range sensor and on the depth camera, each scene its own
# PX4 boot (its own heading offset, N(0, 6.4 deg), as measured over 22 real-PX4 flights). The
# estimator PX4_SIH of sensing_forests.yaml gives every flight the same errors (seed 1).
# 100 forests x 2 = 200 flights. Rows: docs/studies/sensing/sensing_forests_*_boots*.parquet.
version: 1
name: sensing_forests_boots_heading
runner: mavlink
scenes:
  - generator: forest
    seeds: {from: 0, to: 99}
vehicles: [px4_sih_quadx]
gains: {file: ../gains/sih_rate.yaml}
sensing:
  sense: [range, depth]
disturbances:
  estimator: {estimator: px4_sih_boots, estimator_seed: scene}
runner_options:
  t_max_s: 90
  rate_hz: 100
  pos_tol_m: 0.5
  vel_tol_mps: 0.5
  airborne: true
