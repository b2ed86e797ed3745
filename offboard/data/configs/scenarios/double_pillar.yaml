# RotorPy's double-pillar room: 7 x 10 x 3.5 m, two pillars 2 m apart across the way (issue 17). ENU.
version: 1
name: double_pillar
map: ../worlds/double_pillar.json
start: [0.0, -4.0, 1.0]
goal: [0.0, 4.0, 1.0]
fly:
  vehicle: ../vehicles/px4_sih_quadx.yaml
  gains: ../gains/sih_rate.yaml
  t_max_s: 90.0
