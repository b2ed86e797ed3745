# Through a 2.5 m gap between two walls (issue 17). ENU.
version: 1
name: wall_gap_2p5
map: ../maps/wall_gap_2p5.yaml
start: [0.0, -6.0, 1.5]
goal: [0.0, 6.0, 1.5]
fly:
  vehicle: ../vehicles/px4_sih_quadx.yaml
  gains: ../gains/sih_rate.yaml
  t_max_s: 90.0
