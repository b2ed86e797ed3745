# A 12 m x 12 m room under a 2.6 m ceiling (issue 17's envelope scenes). ENU, metres.
version: 2
frame: ENU
ground: {z: 0.0}
bounds: {extents: [-6.0, 6.0, -6.0, 6.0, 0.0, 2.6]}
obstacles: []
