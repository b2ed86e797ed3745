# Three rooms in a row joined by doors on opposite sides (issue 18). ENU.
version: 1
name: rooms_doors
map: ../maps/rooms_doors.yaml
start: [4.0, 0.0, 1.5]
goal: [26.0, 0.0, 1.5]
fly:
  vehicle: ../vehicles/px4_sih_quadx.yaml
  gains: ../gains/sih_rate.yaml
  t_max_s: 120.0
