"""The obstacle primitives: one module per kind (plane.py, box.py, ellipsoid.py), each declaring
its distance, its collision check, the law's jets and steering surface, its inflation, its map
schema, its viewer mesh and figure, as one `Primitive` (spec.py); registry.py lists them, and
dispatch.py generates the compiled dispatch by kind from that list. A neutral package: the law,
the route, the config loader, the viewer and the simulator all use it (docs/ARCHITECTURE.md).

The classic cylinders and spheres (the paper's steering terms, their own arrays and spatial index)
are not kinded primitives: their distances are in offboard/geometry.py, their law terms in
offboard/control/kernels.py.
"""
