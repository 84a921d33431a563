name: ktp-side-by-side-arc
description: KTP situation side-by-side, robot arc
room: lab
duration: 8.726173279
outfit: 0
skeleton: kinect20
robot: {start: [-1, 0, 0], motion: arc, speed: 0.15, turn_rate: 0.11, amplitude_deg: 28.64788976}
people:
  - id: 1
    start: [8.1, -1.3, 180]
    enter: 0.5
    leave: true
    script:
      - {walk: [[2.8, -1.3]], speed: 1.15}
      - {walk: [[1.8, -2.4], [0.8, -3]], speed: 1.15}
  - id: 2
    start: [8.1, -0.6, 180]
    enter: 0.5
    leave: true
    script:
      - {walk: [[2.8, -0.6]], speed: 1.15}
      - {walk: [[2.4, -2.4], [1.4, -3]], speed: 1.15}
