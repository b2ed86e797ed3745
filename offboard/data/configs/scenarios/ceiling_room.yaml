# Across a room under a 3 m ceiling (the grown ceiling 0.75 m above the flight) (issue 17). ENU.
version: 1
name: ceiling_room
map: ../maps/ceiling_room.yaml
start: [-4.0, -4.0, 1.5]
goal: [4.0, 4.0, 1.5]
fly:
  vehicle: ../vehicles/px4_sih_quadx.yaml
  gains: ../gains/sih_rate.yaml
  t_max_s: 90.0
