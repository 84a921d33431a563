name: ktp-group-rotation
description: KTP situation group, robot rotation
room: lab
duration: 21.23868345
outfit: 0
skeleton: kinect20
robot: {start: [-1, 0, 0], motion: rotation, speed: 0.15, turn_rate: 0.11, amplitude_deg: 28.64788976}
people:
  - id: 1
    start: [0.8, -3, 0]
    enter: 1.398395429
    leave: true
    script:
      - {walk: [[5.173201893, -0.422687876]], speed: 1.1}
      - {stand: 7.779893676, face: -162.8112661}
      - {walk: [[8.9, -1.5]], speed: 1.028409095}
  - id: 2
    start: [-0.3, 2.6, 0]
    enter: 1.023448159
    leave: true
    script:
      - {walk: [[4.608495275, -6.01444338e-05]], speed: 1.1}
      - {stand: 7.596234885, face: -90.81126615}
      - {walk: [[1.5, 3.9]], speed: 1.042404929}
  - id: 3
    start: [1.5, -3.2, 0]
    enter: 2.705593421
    leave: true
    script:
      - {walk: [[4.032048475, -0.4065289021]], speed: 1.1}
      - {stand: 7.530101478, face: -18.81126615}
      - {walk: [[0.8, -3]], speed: 1.24259341}
  - id: 4
    start: [8.9, -1.5, 0]
    enter: 1.940028927
    leave: true
    script:
      - {walk: [[4.240491379, -1.080368141]], speed: 1.1}
      - {stand: 7.502932566, face: 53.18873385}
      - {walk: [[1.5, -3.2]], speed: 1.139104399}
  - id: 5
    start: [1.5, 3.9, 0]
    enter: 0.74
    leave: true
    script:
      - {walk: [[4.945762977, -1.090354936]], speed: 1.1}
      - {stand: 7.841069784, face: 125.1887339}
      - {walk: [[-0.3, 2.6]], speed: 1.227380726}
