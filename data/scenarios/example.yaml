# An example scenario (docs/simulator.md, "Scenario files"):
#   rgbd-people simulate --scenario data/scenarios/example.yaml --seed 1 --output out/example
name: example
description: two people cross in front of a robot that drives forward and back
room: lab                  # a built-in room (lab, office, corridor) or a room file (relative to this file)
duration: 12               # seconds
outfit: 0                  # another number: everybody wears other clothes (same bodies)
skeleton: kinect20         # joint set of the ground-truth skeletons: kinect20 or nite15
sensor: {mount_height: 1.2, mount_tilt_deg: 5}   # overrides of sensor.* parameters
robot:
  start: [-1.0, 0.0, 0]    # x, y (m), heading (degrees)
  motion: translation      # still, translation, rotation, arc
  speed: 0.15              # m/s (KTP: 0.15)
people:
  - id: 1
    height: 1.82           # optional: drawn from the seed when absent
    start: [6.0, -1.5, 180]
    script:
      - {walk: [[3.0, -0.5], [3.0, 1.5]], speed: 1.2}
      - {stand: 2, face: 180}
      - {action: wave}
      - {turn: 2, rate: 1.5}
  - id: 2
    female: true
    start: [3.0, 2.5, -90]
    enter: 1.0             # absent before 1 s
    leave: true            # absent once the script has ended
    script:
      - {walk: [[4.5, -1.0], [7.0, -1.4], [8.9, -1.5]]}
