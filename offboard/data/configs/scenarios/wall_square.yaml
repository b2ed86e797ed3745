# Square at a wall 8 m wide, the goal behind it (issue 17). ENU.
version: 1
name: wall_square
map: ../maps/wall_square.yaml
start: [0.0, -8.0, 1.5]
goal: [0.0, 4.0, 1.5]
fly:
  vehicle: ../vehicles/px4_sih_quadx.yaml
  gains: ../gains/sih_rate.yaml
  t_max_s: 90.0
