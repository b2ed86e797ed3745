# Along a corridor with a right-angle turn (issue 18). ENU.
version: 1
name: corridor_turn
map: ../maps/corridor_turn.yaml
start: [2.0, 1.5, 1.5]
goal: [18.5, 18.0, 1.5]
fly:
  vehicle: ../vehicles/px4_sih_quadx.yaml
  gains: ../gains/sih_rate.yaml
  t_max_s: 120.0
