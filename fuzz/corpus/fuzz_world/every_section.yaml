name: small
seed: 7
materials:
  - {name: rubber, backscatter: 0.1, collides: true}
  - {name: asphalt, friction: 0.9}
route:
  points: [[-12, -8], [12, -8], [14, 0], [12, 8], [-12, 8]]
  spacing_m: 0.25
  start_at_m: 3
terrain:
  material: short_grass
  margin_m: 6
  cell_m: 0.25
  elevation_m: 0.3
  wavelength_m: 20
  roughness_m: 0.01
  route_material: gravel
  route_width_m: 2
  potholes: {density_per_100m2: 0.5, depth_m: [0.1, 0.2], radius_m: [0.3, 0.5]}
  patches:
    - {material: asphalt, polygon: [[-4, -4], [4, -4], [4, 4], [-4, 4]], flatten: true}
objects:
  - {kind: tree, density_per_100m2: 0.5, offset_m: [3, 6]}
  - {kind: bush, side: left, from_m: 5, to_m: 30, offset_m: [2.5, 5]}
  - {kind: grass, polygon: [[-3, -3], [3, -3], [3, 3]], density_per_100m2: 20}
  - {kind: vehicle, layout: row, from_m: 10, to_m: 20, spacing_m: 3, fill: 0.5, jitter_m: 0.1}
buildings:
  - {center: [0, 14], size_m: [4, 3], yaw_deg: 10, height_m: 3, material: concrete}
domes:
  - {center: [-20, 0], radius_m: 3, height_m: 2}
fences:
  - {from_m: 0, to_m: 20, offset_m: 4}
  - {points: [[-15, -12], [15, -12]]}
gates:
  - {at_m: 40, width_m: 3, height_m: 2.5, wing_m: 2}
garages:
  - {at_m: 60, length_m: 5, width_m: 3.5, height_m: 3}
meshes:
  - {file: mesh.obj, material: rubber, position: [0, -12, 0], yaw_deg: 45, scale: 0.5}
