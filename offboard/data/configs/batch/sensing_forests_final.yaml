# Issue 21's done-when figures on the final flight code (the heading from the returns, giving way,
# the one-layer planar map, the Hold point): the 100 seeded forests through the bundled simulator
# with its estimator (PX4_SIH), no map: the planar range sensor and the depth camera, nominal.
# 100 forests x 2 = 200 flights. Rows: docs/studies/sensing/sensing_forests_final.parquet. The
# degraded camera is sensing_forests_degraded.yaml (not re-run on this code).
version: 1
name: sensing_forests_final
runner: mavlink
scenes:
  - generator: forest
    seeds: {from: 0, to: 99}
vehicles: [px4_sih_quadx]
gains: {file: ../gains/sih_rate.yaml}
sensing:
  sense: [range, depth]
disturbances:
  estimator: {estimator: px4_sih}
runner_options:
  t_max_s: 90
  rate_hz: 100
  pos_tol_m: 0.5
  vel_tol_mps: 0.5
  airborne: true
