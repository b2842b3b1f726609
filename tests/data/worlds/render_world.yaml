# A tiny flat world for the renderer's tests (tests/tools/render/): about 40 x 40 m of level
# short grass with a gravel track along a rounded 20 x 20 m square route, and three boxes.
name: render_world
seed: 1
route:
  name: render_square
  points: [[-10, -10], [0, -10], [10, -10], [10, 0], [10, 10], [0, 10], [-10, 10], [-10, 0]]
terrain:
  material: short_grass
  margin_m: 10
  cell_m: 0.25
  elevation_m: 0
  roughness_m: 0
  route_material: gravel
  route_width_m: 2.0
buildings:
  - {center: [0, -5], size_m: [2, 2], height_m: 2}                       # concrete, left of the drive
  - {center: [6, -14], size_m: [4, 1.8], height_m: 1.5, material: car_metal}  # right of the drive
  - {center: [14, 0], size_m: [3, 3], height_m: 3}
