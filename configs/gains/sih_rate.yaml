# Rate-level gains for PX4 SIH's quadrotor (1 kg) through PX4's rate loop: the set that flew the
# SIH forest in the study of RATE_LOOP_NOTES.md (reached in 39.5 s, clearance 0.70 m, no saturation).
kp: 0.15      # N/m
kv: 0.9       # N/(m/s). Damping ratio 0.9 / (2 sqrt(0.15)) = 1.16
kz1: 6.0      # 1/s. ~0.55 of the SIH rate loop's ~11 rad/s bandwidth: clean; 8-12 saturated rotors
kz2: 0.0      # unused by the rate-level chain
kobs: 2.0     # N m
katt: 1.0
kreg: 0.1
lam: 0.1      # m/s
delta: 0.05   # m/s
eps: 0.5      # m
k_d: 10.0     # 1/m
k_e: 5.0      # s/m^2
rd: 3.0       # m
u_floor_frac: 0.2   # of m g
ki: 0.03      # N/(m s). < kv kp / m = 0.135
integral_limit_n: 1.5    # N. 15 % of m g
