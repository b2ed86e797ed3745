# The quadrotor of Garimella et al. (CDC 2016), Fig. 2: 0.5 kg, J = diag(.003,.003,.005) kg m^2.
# Top-level keys: the companion's model of the vehicle (docs/CONTRACTS.md). `sim:` is the simulator's.
name: paper_quadrotor
mav_type: quadrotor
mass_kg: 0.5                       # paper
inertia_kgm2: [0.003, 0.003, 0.005]  # paper, body FRD
thrust_axis_frd: [0, 0, -1]        # rotors push along body -z (up when level)
gravity_mps2: 9.81
max_thrust_n: 10.0                 # 4 x 2.5 N: hover (4.905 N) at ~0.49, like PX4 SIH
hover_thrust: 0.4905               # 4.905 N / 10 N
thrust_min: 0.05                   # keep the rotors spinning; PX4 idles near this
thrust_max: 0.95                   # leave 5 % for the rate loop's attitude authority
linear_drag_nspm: 0.0              # the paper's model has no drag
rate_max_radps: [6.0, 6.0, 3.5]    # small airframe: roll/pitch 344 deg/s, yaw 200 deg/s (MC_YAWRATE_MAX)
tilt_max_deg: 45.0                 # as PX4's MPC_TILTMAX_AIR default
radius_m: 0.15                     # rotor tip to centre

# Owned by the simulator (sim/profile.py documents every key): a small quad X with SIH's model.
sim:
  model: quad_x
  physics_dt_s: 0.002         # faster body than SIH's: 500 Hz physics and rate loop
  estimator: "off"            # the paper's ideal runs: telemetry is the true state
  rotor_thrust_max_n: 2.5     # 4 x 2.5 N = max_thrust_n
  rotor_torque_max_nm: 0.025
  arm_length_m: 0.15
  motor_tau_s: 0.02
  drag_linear_nspm: 0.0       # the paper's model has no drag
  drag_angular_nmsprad: 0.001
  mix_roll_pitch: 0.7071
  mix_yaw: 1.0
  gyro_cutoff_hz: 80.0
  dgyro_cutoff_hz: 40.0
  land_detect_s: 1.0
  rate_pid:
    roll:  {p: 0.05, i: 0.1, d: 0.0008, ff: 0.0, int_lim: 0.3}
    pitch: {p: 0.05, i: 0.1, d: 0.0008, ff: 0.0, int_lim: 0.3}
    yaw:   {p: 0.3,  i: 0.1, d: 0.0,    ff: 0.0, int_lim: 0.3}
