name: reid-b
description: "re-identification session b: 2 people one at a time, office, other light"
room: office
light: {direction: [-0.6, -0.2, 1], ambient: 0.5, diffuse: 0.45}
duration: 23.43154923
outfit: 0
skeleton: kinect20
robot: {start: [-0.5, 0, 0], motion: still, speed: 0.15, turn_rate: 0.11, amplitude_deg: 28.64788976}
people:
  - id: 1
    start: [5, -1.6, 180]
    leave: true
    script:
      - {walk: [[1.8, -0.9]], speed: 1.1}
      - {turn: 4.188790205, rate: 1.5}
      - {walk: [[4.4, -1.95]], speed: 1.1}
  - id: 2
    start: [5, -1.6, 180]
    enter: 11.71577461
    leave: true
    script:
      - {walk: [[1.8, -0.9]], speed: 1.1}
      - {turn: 4.188790205, rate: 1.5}
      - {walk: [[4.4, -1.95]], speed: 1.1}
