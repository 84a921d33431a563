# Built-in room "lab": a 10 x 7 m laboratory with a door, tables, boxes, a divider, a coat stand and a plant.
# The robot usually starts at the origin looking along +x. Schema: docs/simulator-sensor.md.
name: lab
floor:
  tilt_deg: 0
  material: {rgb: [150, 140, 125], rgb2: [135, 125, 110], texture: checks, texture_scale: 0.5}
ceiling: {height: 2.8, material: {rgb: [235, 235, 230]}}   # walls default to this height
light: {direction: [0.4, -0.3, 1.0], ambient: 0.4, diffuse: 0.6}
walls:
  - {from: [-1.5, -3.5], to: [8.5, -3.5], material: {rgb: [215, 210, 200]}}
  - {from: [8.5, -3.5], to: [8.5, 3.5], material: {rgb: [200, 205, 215]},
     openings: [{at: 2.0, width: 0.9, height: 2.1}]}
  - {from: [8.5, 3.5], to: [-1.5, 3.5], material: {rgb: [215, 210, 200]},
     openings: [{at: 7.0, width: 1.0, height: 2.1}]}
  - {from: [-1.5, 3.5], to: [-1.5, -3.5], material: {rgb: [190, 195, 200]}}
objects:
  - {type: table, at: [4.0, -2.6], size: [1.6, 0.8, 0.75], material: {rgb: [160, 110, 70], texture: stripes, texture_scale: 0.03, rgb2: [140, 95, 60]}}
  - {type: table, at: [6.5, 2.7], size: [1.2, 0.7, 0.72], yaw_deg: 10, material: {rgb: [230, 230, 225]}}
  - {type: box, centre: [7.6, -2.8, 0.3], size: [0.6, 0.5, 0.6], yaw_deg: 15, material: {rgb: [180, 140, 90]}}
  - {type: box, centre: [7.6, -2.8, 0.8], size: [0.45, 0.4, 0.4], yaw_deg: 5, material: {rgb: [170, 130, 85]}}
  - {type: box, centre: [2.2, 3.0, 0.25], size: [0.5, 0.5, 0.5], material: {rgb: [25, 25, 30], ir_reflectivity: 0.05}}
  - {type: divider, from: [5.5, 0.8], to: [5.5, 2.4], height: 1.7, thickness: 0.05, material: {rgb: [70, 90, 140]}}
  - {type: coat_stand, at: [0.2, 3.0], height: 1.75}
  - {type: plant, at: [8.0, 3.0], height: 1.6}
