# Across a room under a 2.6 m ceiling (issue 17). ENU.
version: 1
name: ceiling_room
map: ../maps/ceiling_room.yaml
start: [-4.0, -4.0, 1.2]
goal: [4.0, 4.0, 1.2]
fly:
  vehicle: ../vehicles/px4_sih_quadx.yaml
  gains: ../gains/sih_rate.yaml
  t_max_s: 90.0
