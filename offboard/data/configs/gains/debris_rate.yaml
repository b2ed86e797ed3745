# Rate-level gains for the nanosatellite flown by the companion through the simulator's
# reaction-wheel rate loop. Slower than the torque-level set: slews are limited to 0.5 rad/s.
kp: 0.004     # N/m
kv: 0.05      # N/(m/s). Total damping kv + 1/kz1 = 0.55 (critical 0.25): the chain supplies most of it
kz1: 2.0      # 1/s. z1 ~ -v/kz1 adds 1/kz1 of damping (0.5 N/(m/s)); 0.5 overdamps 8x and stalls 4.5 m short in 900 s
kz2: 0.0      # unused
kobs: 0.3     # N m
katt: 1.0
kreg: 0.1
lam: 0.01     # m/s
delta: 0.005  # m/s
eps: 0.5      # m
k_d: 10.0     # 1/m
k_e: 50.0     # s/m^2
rd: 3.0       # m
u_floor_frac: 0.05  # of max thrust
observer_bw_radps: 0.0   # no gravity, no hover thrust to get wrong: no force observer
force_limit_n: 0.0
k_yaw: 0.0               # a single-thruster satellite has no heading to hold
stall_window_s: 120.0    # s. The satellite crosses the debris at 0.02-0.05 m/s: 8 s is no window for it
stall_progress_m: 0.3    # m
