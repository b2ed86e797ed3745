# Sensing at its limit (issue 21): a 5 cm pole on the straight line, flown with no map on a sensor
# (`offboard fly --scenario thin_pole --sense depth|range`). ENU.
version: 1
name: thin_pole
map: ../maps/thin_pole.yaml
start: [0.0, -12.0, 1.5]
goal: [0.0, 12.0, 1.5]
fly:
  vehicle: ../vehicles/px4_sih_quadx.yaml
  gains: ../gains/sih_rate.yaml
  t_max_s: 90.0
