# Start inside a courtyard, the goal beyond its back wall (issue 18). ENU.
version: 1
name: courtyard
map: ../maps/courtyard.yaml
start: [0.0, 2.0, 1.5]
goal: [0.0, 12.0, 1.5]
fly:
  vehicle: ../vehicles/px4_sih_quadx.yaml
  gains: ../gains/sih_rate.yaml
  t_max_s: 120.0
