# Rate-level gains (mapping (c) of RATE_LOOP_NOTES.md) for the paper's quadrotor flown by the
# companion through a PX4-like rate loop. kz2 is unused at this level.
kp: 0.3       # N/m. Stiffer than the torque-level set (0.1): with a route the pull is capped (goal_saturation_m) and the speed set by the route follower, so kp only shapes the last metres (sqrt(kp/m) = 0.77 rad/s: the Quickstart ends within 0.1 m in ~25 s where kp 0.1 took ~50 s)
goal_saturation_m: 8.0   # m. Pseudo-Huber goal potential: pull capped at kp L = 2.4 N (tilt <= 26 deg for 0.5 kg)
kv: 0.6       # N/(m/s). Damping ratio kv / (2 sqrt(kp m)) = 0.77, plus the 1/kz1 the z1 loop adds
kz1: 5.0      # 1/s. Must stay well below the inner rate loop's bandwidth (~0.5 of ~10 rad/s); 18 diverges
kz2: 0.0      # unused by the rate-level chain
kobs: 1.5     # N m. As the torque-level set
kobs_surface: 4.0   # N m. Planes, boxes, capsules, ellipsoids: flying square at a flat face needs a 90-degree turn; the closest approach is s0 exp(-m V / (c kobs_surface)) (docs/OBSTACLES.md), ~0.35 s0 at 3 m/s
katt: 1.0
kreg: 0.1
lam: 0.1      # m/s
delta: 0.05   # m/s
eps: 0.5      # m. k_d eps = 5
k_d: 10.0     # 1/m
k_e: 5.0      # s/m^2
rd: 3.0       # m
u_floor_frac: 0.2   # of m g (RATE_LOOP_NOTES)
observer_bw_radps: 1.0   # rad/s. Force observer (observer.py): learns a hover-thrust error in ~1 s
force_limit_n: 0.74      # N. 15 % of m g: covers a 15 % hover-thrust error
k_yaw: 1.0               # 1/s. Heading hold (the rate loop's yaw bandwidth is ~3 rad/s)
yaw_rate_max_radps: 0.5  # rad/s
route_v_max_mps: 4.0     # m/s. The paper's forest flight reaches about 4 m/s
route_speed_per_m: 4.0   # 1/s. Speed limit 0.3 + 4 s m/s near a surface s away (0.5 m: 2.3 m/s); this 0.5 kg airframe turns twice as fast as the SIH quadrotor (rates to 6 rad/s)
