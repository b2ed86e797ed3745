# Sensing at its limit (issue 21): a 5 cm thick wall seen edge-on, the straight line running into its
# end and along it, flown with no map on a sensor (`offboard fly --scenario edge_on_wall --sense ...`). ENU.
version: 1
name: edge_on_wall
map: ../maps/edge_on_wall.yaml
start: [-12.0, 0.0, 1.5]
goal: [12.0, 0.0, 1.5]
fly:
  vehicle: ../vehicles/px4_sih_quadx.yaml
  gains: ../gains/sih_rate.yaml
  t_max_s: 90.0
