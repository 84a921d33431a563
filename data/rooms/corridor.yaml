# Built-in room "corridor": a 2.6 m wide, 20 m long corridor with side doors and a slightly tilted floor.
# The robot usually starts at the origin looking along +x. Schema: docs/simulator-sensor.md.
name: corridor
floor:
  tilt_deg: 1.5
  tilt_axis_deg: 90
  material: {rgb: [120, 125, 130], rgb2: [105, 110, 115], texture: noise, texture_scale: 0.2}
ceiling: {height: 2.6, material: {rgb: [235, 235, 230]}}   # walls default to this height
light: {direction: [0.0, 0.2, 1.0], ambient: 0.45, diffuse: 0.55}
walls:
  - {from: [-2.0, -1.3], to: [18.0, -1.3], material: {rgb: [225, 225, 215], rgb2: [205, 205, 195], texture: stripes, texture_scale: 1.2},
     openings: [{at: 5.0, width: 0.9, height: 2.1}, {at: 12.0, width: 0.9, height: 2.1}]}
  - {from: [18.0, 1.3], to: [-2.0, 1.3], material: {rgb: [225, 225, 215]},
     openings: [{at: 9.0, width: 1.2, height: 2.2}]}
  - {from: [18.0, -1.3], to: [18.0, 1.3], material: {rgb: [180, 190, 200]}}
  - {from: [-2.0, 1.3], to: [-2.0, -1.3], material: {rgb: [180, 190, 200]}}
objects:
  - {type: box, centre: [7.5, 1.05, 0.45], size: [0.4, 0.4, 0.9], material: {rgb: [60, 60, 180]}}
  - {type: box, centre: [14.0, -1.0, 0.6], size: [0.5, 0.5, 1.2], material: {rgb: [40, 40, 40], ir_reflectivity: 0.1}}
  - {type: plant, at: [3.0, 1.0], height: 1.5}
  - {type: coat_stand, at: [10.5, -1.0], height: 1.8}
