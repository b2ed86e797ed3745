# PX4 SIH quadrotor (airframe 10040) with PX4 v1.16 default parameters (../shared/px4_reference).
name: px4_sih_quadx
mav_type: quadrotor
mass_kg: 1.0                       # SIH_MASS
inertia_kgm2: [0.025, 0.025, 0.030]  # SIH_IXX, SIH_IYY, SIH_IZZ
thrust_axis_frd: [0, 0, -1]
gravity_mps2: 9.81
max_thrust_n: 20.0                 # 4 x SIH_T_MAX (5 N)
hover_thrust: 0.49                 # MPC_THR_HOVER as measured on SIH (9.81/20 = 0.4905)
thrust_min: 0.05
thrust_max: 0.95
linear_drag_nspm: 1.0              # SIH_KDV: the companion cancels it in the law (RATE_LOOP_NOTES)
rate_max_radps: [3.84, 3.84, 3.49] # MC_ROLLRATE_MAX = MC_PITCHRATE_MAX 220 deg/s, MC_YAWRATE_MAX 200 deg/s
radius_m: 0.25                     # SIH_L_ROLL 0.2 m arm + rotor
