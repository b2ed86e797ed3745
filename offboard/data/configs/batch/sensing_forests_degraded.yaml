# Issue 21's study (docs/SENSING.md): the seeded forests the real-PX4 suite flies, through the
# bundled simulator (PX4 SIH's quadrotor with its EKF2-like estimator errors, lockstep, 100 Hz),
# the companion on its defaults, with no map, on a degraded depth camera: 100 ms latency, 10 %
# dropouts and a 60 deg field of view at once. 100 flights (sensing_forests.yaml has the reference).
version: 1
name: sensing_forests_degraded
runner: mavlink
scenes:
  - generator: forest
    seeds: {from: 0, to: 99}
vehicles: [px4_sih_quadx]
gains: {file: ../gains/sih_rate.yaml}
sensing:
  sense: [depth]
  latency_ms: 100       # capture to the companion, on top of the transport
  dropout: 0.1          # of the pixels: no return
  fov_deg: 60           # horizontal (vertical 41 deg: the same aspect)
disturbances:
  estimator: {estimator: px4_sih}
runner_options:
  t_max_s: 90
  rate_hz: 100
  pos_tol_m: 0.5
  vel_tol_mps: 0.5
  airborne: true
