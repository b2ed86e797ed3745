# Issue 21's study, the planar range sensor (72 bins of 5 deg, 0.2-12 m, 10 Hz): the first 20
# seeded forests through the bundled simulator with its estimator, no map; nominal, and degraded
# (100 ms latency, 10 % dropouts, the 12 bins of the 60 deg ahead). 20 forests x 2 = 40 flights.
version: 1
name: sensing_forests_range
runner: mavlink
scenes:
  - generator: forest
    seeds: {from: 0, to: 19}
vehicles: [px4_sih_quadx]
gains: {file: ../gains/sih_rate.yaml}
sensing:
  - {sense: range}
  - {sense: range, latency_ms: 100, dropout: 0.1, fov_deg: 60}
disturbances:
  estimator: {estimator: px4_sih}
runner_options:
  t_max_s: 90
  rate_hz: 100
  pos_tol_m: 0.5
  vel_tol_mps: 0.5
  airborne: true
