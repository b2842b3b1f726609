name: hm
route:
  points: [[2, 2], [12, 2], [12, 12], [2, 12]]
terrain:
  heightmap: {file: heightmap.png, origin: [0, 0], cell_m: 0.25, scale_m: 0.001, offset_m: -1}
