# failed: overlap 0.01733 m of floor and b0 at t = 2.32 s, over 0.25 of 0.03973 m
# half b0 0.0397267
# half b1 0.0862899
# half b2 0.0799777
# half b3 0.267214
# half b4 0.208186
# physics fuzz, seed 4
guidesim: 1
name: fuzz
duration: 3
fps: 10
bodies:
  - {name: floor, type: static, shape: {plane: {}}}
  - {name: bumps, type: static, shape: {mesh: {file: floor_bumps.obj, collision: mesh}}, position: [0, 0.001, 0]}
  - name: b0
    shape: {mesh: {file: cube.obj, scale: [0.0794533, 0.0794533, 0.0794533]}}
    mass: 0.122685
    position: [-0.9, 1.73157, -0.45]
    rotation: {axis: [-0.104544, 0.349578, 0.797522], angle: 136.182}
    velocity: [3.30296, -2.64423, -0.226188]
    angular_velocity: [-215.207, -96.9486, 135.268]
    friction: 0.740513
    restitution: 0.819404
  - name: b1
    shape: {mesh: {file: cube.obj, scale: [0.17258, 0.17258, 0.17258]}}
    mass: 1.04385
    position: [0, 2.22942, -0.45]
    rotation: {axis: [0.847778, 0.792372, 0.311196], angle: 48.7019}
    velocity: [-1.92111, -3.34113, -3.20022]
    angular_velocity: [223.957, -290.665, -197.39]
    friction: 0.0337747
    restitution: 0.703074
  - name: b2
    shape: {mesh: {file: cube.obj, scale: [0.159955, 0.159955, 0.159955]}}
    mass: 0.320984
    position: [0.9, 1.94906, -0.45]
    rotation: {axis: [-0.633842, 0.945465, 0.588052], angle: 22.6889}
    velocity: [0.888953, 2.2423, 3.55418]
    angular_velocity: [-67.807, 207.356, -72.4269]
    friction: 0.578003
    restitution: 0.642045
  - name: b3
    shape: {sphere: {radius: 0.267214}}
    mass: 0.137078
    position: [-0.9, 1.65409, 0.45]
    rotation: {axis: [0.981632, -0.527852, 0.361051], angle: 91.5776}
    velocity: [-2.79301, 2.71539, 1.98729]
    angular_velocity: [-88.3999, 252.365, 284.988]
    friction: 0.110824
    restitution: 0.727564
  - name: b4
    shape: {cylinder: {radius: 0.208186, length: 0.487343}}
    mass: 1.03759
    position: [0, 0.811398, 0.45]
    rotation: {axis: [-0.390201, 0.932709, 0.240006], angle: 87.0861}
    velocity: [-0.101269, -2.60208, -1.43113]
    angular_velocity: [352.639, 25.7935, 164.689]
    friction: 0.710214
    restitution: 0.374506
scripts:
  - name: watch
    states:
      - name: a
        transitions:
          - {when: {contact: [b0, floor]}, to: b}
      - name: b
        transitions:
          - {when: {after: 0.05}, to: a}
