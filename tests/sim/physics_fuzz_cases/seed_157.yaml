# failed: overlap 0.02769 m of floor and b0 at t = 2 s, over 0.25 of 0.07034 m
# half b0 0.0703391
# physics fuzz, seed 157
guidesim: 1
name: fuzz
duration: 3
fps: 10
bodies:
  - {name: floor, type: static, shape: {plane: {}}}
  - name: b0
    shape: {cylinder: {radius: 0.0703391, length: 0.266828}}
    mass: 0.890562
    position: [-0.9, 1.83606, -0.45]
    rotation: {axis: [0.940565, -0.898567, 0.762057], angle: 115.24}
    velocity: [1.79123, -3.21668, 2.56418]
    angular_velocity: [204.868, 9.63157, 273.146]
    friction: 0.18756
    restitution: 0.0476182
scripts:
  - name: watch
    states:
      - name: a
        transitions:
          - {when: {contact: [b0, floor]}, to: b}
      - name: b
        transitions:
          - {when: {after: 0.05}, to: a}
