# A roofed U (a cave) open toward the start, the goal behind its closed end (issue 18). ENU.
version: 1
name: u_trap
map: ../maps/u_trap.yaml
start: [0.0, -4.0, 1.5]
goal: [0.0, 12.0, 1.5]
fly:
  vehicle: ../vehicles/px4_sih_quadx.yaml
  gains: ../gains/sih_rate.yaml
  t_max_s: 120.0
