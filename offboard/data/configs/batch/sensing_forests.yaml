# Issue 21's study (docs/SENSING.md): the seeded forests the real-PX4 suite flies, through the
# bundled simulator (PX4 SIH's quadrotor with its EKF2-like estimator errors, lockstep, 100 Hz),
# the companion on its defaults: with the map (the reference), and with no map on the depth camera
# (D435-like, 87 x 58 deg, 15 Hz). 100 forests x 2 = 200 flights. The degraded camera:
# sensing_forests_degraded.yaml; the planar range sensor: sensing_forests_range.yaml.
version: 1
name: sensing_forests
runner: mavlink
scenes:
  - generator: forest
    seeds: {from: 0, to: 99}
vehicles: [px4_sih_quadx]
gains: {file: ../gains/sih_rate.yaml}
sensing:
  sense: [map, depth]
disturbances:
  estimator: {estimator: px4_sih}
runner_options:
  t_max_s: 90
  rate_hz: 100
  pos_tol_m: 0.5
  vel_tol_mps: 0.5
  airborne: true
