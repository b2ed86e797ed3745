# Rate-level gains for the nanosatellite flown by the companion through the simulator's
# reaction-wheel rate loop. Slower than the torque-level set: slews are limited to 0.5 rad/s.
kp: 0.004     # N/m
kv: 0.253     # N/(m/s). Critically damped with m = 4 kg
kz1: 0.5      # 1/s. Well below the attitude loop's bandwidth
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
ki: 0.0       # no gravity, no hover thrust to get wrong
integral_limit_n: 0.0
