# Built-in room "office": a 7 x 6 m office with desks, a room divider, shelves and a plant.
# The robot usually starts at the origin looking along +x. Schema: docs/simulator-sensor.md.
name: office
floor:
  tilt_deg: 0
  material: {rgb: [90, 100, 120], rgb2: [80, 90, 110], texture: noise, texture_scale: 0.05}
ceiling: {height: 2.7, material: {rgb: [235, 235, 230]}}   # walls default to this height
light: {direction: [-0.3, 0.3, 1.0], ambient: 0.35, diffuse: 0.65}
walls:
  - {from: [-1.0, -3.0], to: [6.0, -3.0], material: {rgb: [230, 225, 210]}}
  - {from: [6.0, -3.0], to: [6.0, 3.0], material: {rgb: [210, 220, 230]},
     openings: [{at: 4.5, width: 0.9, height: 2.1}]}
  - {from: [6.0, 3.0], to: [-1.0, 3.0], material: {rgb: [230, 225, 210]}}
  - {from: [-1.0, 3.0], to: [-1.0, -3.0], material: {rgb: [210, 220, 230]}}
objects:
  - {type: table, at: [3.0, -2.5], size: [1.4, 0.7, 0.74], material: {rgb: [200, 200, 200]}}
  - {type: table, at: [5.4, 0.0], size: [0.7, 1.4, 0.74], material: {rgb: [200, 200, 200]}}
  - {type: box, centre: [3.0, -2.6, 0.95], size: [0.5, 0.05, 0.4], material: {rgb: [20, 20, 20], ir_reflectivity: 0.05}}
  - {type: box, centre: [1.5, 2.8, 0.9], size: [1.2, 0.35, 1.8], material: {rgb: [150, 100, 60], rgb2: [110, 70, 40], texture: stripes, texture_scale: 0.45}}
  - {type: divider, from: [3.5, -0.5], to: [3.5, 1.3], height: 1.6, thickness: 0.06, material: {rgb: [110, 130, 110], rgb2: [95, 115, 95], texture: noise, texture_scale: 0.02}}
  - {type: box, centre: [0.5, -2.7, 0.2], size: [0.4, 0.3, 0.4], material: {rgb: [40, 150, 200]}}
  - {type: plant, at: [5.6, 2.6], height: 1.7}
  - {type: ellipsoid, centre: [4.6, 2.5, 0.3], radii: [0.3, 0.3, 0.3], material: {rgb: [200, 60, 60]}}
