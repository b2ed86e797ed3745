# Rate-level gains for PX4 SIH's quadrotor (1 kg) through PX4's rate loop (mapping (c) of
# RATE_LOOP_NOTES.md), tuned on real PX4 v1.16 SITL with EKF2 in the loop (docs/COMPANION.md,
# "Flying real PX4"). The study's set (kp 0.15, kv 0.9) was too soft for PX4's estimator: 1.9 deg of
# attitude-estimate error tilts the thrust by ~0.3 N, which kp 0.15 N/m turned into ~2 m of offset.
kp: 1.0       # N/m. Near PX4's own position loop (MPC_XY_P 0.95 x MPC_XY_VEL_P_ACC 1.8 = 1.7 /s^2)
goal_saturation_m: 4.0   # m. Pseudo-Huber goal potential: pull capped at kp L = 4 N (tilt <= 22 deg), cruise kp L / kv = 2 m/s
kv: 2.0       # N/(m/s). Damping ratio kv / (2 sqrt(kp m)) = 1.0 (SIH's drag is cancelled by the law)
kz1: 6.0      # 1/s. ~0.55 of the SIH rate loop's ~11 rad/s bandwidth: clean; 8-12 saturated rotors
kz2: 0.0      # unused by the rate-level chain
kobs: 2.0     # N m
kobs_surface: 2.0   # N m. Planes, boxes, capsules, ellipsoids, the ground: as kobs. 6 (for flying square at a face with no way round) made the law's near-face demands exceed PX4's rates in a 2 m gap (281 saturated ticks, a crash); the route (docs/ROUTE.md) now takes the way round, and at 2 every envelope scene flies unsaturated (docs/ENVELOPE.md)
katt: 1.0
kreg: 0.1
lam: 0.1      # m/s
delta: 0.05   # m/s
eps: 0.5      # m
k_d: 10.0     # 1/m
k_e: 5.0      # s/m^2
rd: 3.0       # m. Measured from the grown surface (obstacles + safety margin)
u_floor_frac: 0.2   # of m g
observer_bw_radps: 1.0   # rad/s. Force observer: ~1 s to learn a hover-thrust or tilt error; 5x below the position loop's kz1
force_limit_n: 3.0       # N. 30 % of m g: a 15 % thrust-scale error, 2 deg of tilt error and 1.5 m/s of steady wind
k_yaw: 1.0               # 1/s. Heading hold; PX4's yaw-rate loop has tau ~0.35 s (bandwidth ~2.9 rad/s)
yaw_rate_max_radps: 0.5  # rad/s. Heading corrections never take the roll/pitch rates' share
map_transfer_s: 0.1        # s. A sensed map's refit (every 40-90 ms) enters the rates over ~PX4's rate-loop time constant: on real PX4 the rates jumped to the limit the tick after a refit moved a box (docs/SENSING.md)
velocity_blend_radps: 2.0  # rad/s. Velocity from PX4's position estimate below 0.3 Hz: EKF2's slow velocity bias (0.35 m/s rms east) cut to 0.17
route_v_max_mps: 2.0     # m/s. The law's cruise with the goal far (kp L / kv)
route_speed_per_m: 3.0   # 1/s. Route speed limit 0.3 + 3 s m/s, s the route's clearance to the grown surfaces ahead (docs/ENVELOPE.md): 2 /s flew 34 real-PX4 flights unsaturated but 14 % slower through the CI forests; 3 keeps the largest rate sent at 2.3 rad/s of 3.84 in every envelope scene
route_v_min_mps: 0.05    # m/s. Not 0.3: at 0.3 the speed limit kept 0.4 m/s 0.04 m from a grown wall at a gap's edge on real PX4 (v/s = 10 /s, 37 saturated ticks); the limit must go to zero with the distance
