# Head-on at a trunk at cruise speed: the trunk stands on the straight line (issue 17). ENU.
version: 1
name: headon_trunk
map: ../maps/headon_trunk.yaml
start: [0.0, -15.0, 1.5]
goal: [0.0, 12.0, 1.5]
fly:
  vehicle: ../vehicles/px4_sih_quadx.yaml
  gains: ../gains/sih_rate.yaml
  t_max_s: 90.0
