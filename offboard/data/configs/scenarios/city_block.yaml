# Across a walled city block, through its doors (issue 18). ENU.
version: 1
name: city_block
map: ../maps/city_block.yaml
start: [-25.0, -2.0, 2.0]
goal: [25.0, 22.0, 2.0]
fly:
  vehicle: ../vehicles/px4_sih_quadx.yaml
  gains: ../gains/sih_rate.yaml
  t_max_s: 120.0
