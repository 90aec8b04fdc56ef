# failed: energy from nowhere at t = 1.98 s: 669.58 J, started with 217.9 J
# half b0 0.190574
# half b1 0.154264
# half b2 0.0703337
# half b3 0.309487
# half b4 0.0897445
# half b5 0.120101
# physics fuzz, seed 145
guidesim: 1
name: fuzz
duration: 3
fps: 10
bodies:
  - {name: floor, type: static, shape: {plane: {}}}
  - {name: step, type: static, shape: {box: {size: [1.01189, 0.437921, 0.346319]}}, position: [-0.529142, 0, 0.53554]}
  - name: b0
    shape: {mesh: {file: cube.obj, scale: [0.381147, 0.381147, 0.381147]}}
    mass: 1.55614
    position: [-0.9, 0.996493, -0.45]
    rotation: {axis: [0.938737, 0.438309, 0.692172], angle: 141.426}
    velocity: [-1.16574, -1.50958, -1.83326]
    angular_velocity: [299.844, 136.069, 24.712]
    friction: 0.12122
    restitution: 0.368549
  - name: b1
    shape: {mesh: {file: cube.obj, scale: [0.308528, 0.308528, 0.308528]}}
    mass: 0.778817
    position: [0, 1.97008, -0.45]
    rotation: {axis: [-0.329131, -0.610853, 0.530557], angle: 113.059}
    velocity: [0.542623, -4.93971, -3.54959]
    angular_velocity: [-34.9614, -21.5636, -79.8031]
    friction: 0.809039
    restitution: 0.633886
  - name: b2
    shape: {sphere: {radius: 0.0703337}}
    mass: 0.423515
    position: [0.9, 2.03743, -0.45]
    rotation: {axis: [-0.786858, 0.067736, 0.1882], angle: 68.55}
    velocity: [3.39564, -3.56567, 3.7724]
    angular_velocity: [-90.8037, -174.178, -176.557]
    friction: 0.0531068
    restitution: 0.0555904
  - name: b3
    shape: {sphere: {radius: 0.309487}}
    mass: 0.206848
    position: [-0.9, 1.87323, 0.45]
    rotation: {axis: [-0.380473, 0.804375, 0.441806], angle: 131.125}
    velocity: [-0.538429, -2.8118, 1.79173]
    angular_velocity: [-322.064, 278.354, 205.287]
    friction: 0.754414
    restitution: 0.152614
  - name: b4
    shape: {box: {size: [0.716417, 0.300929, 0.692688]}}
    mass: 1.69845
    position: [0, 1.70188, 0.45]
    rotation: {axis: [-0.803379, -0.838016, 0.855549], angle: 84.5193}
    velocity: [3.30973, -2.68315, 1.5539]
    angular_velocity: [276.13, 355.962, 327.084]
    friction: 0.618329
    restitution: 0.0988306
    deformable: {thickness: 0.0607201, stiffness: 7.59923e+07, damping: 0.0349184}
  - name: b5
    shape: {cylinder: {radius: 0.120101, length: 0.306826}}
    mass: 2.99504
    position: [0.9, 2.33093, 0.45]
    rotation: {axis: [0.590681, -0.219411, 0.438653], angle: 114.349}
    velocity: [1.65751, -3.36282, -1.73629]
    angular_velocity: [-288.942, 308.842, -136.767]
    friction: 0.700503
    restitution: 0.24057
scripts:
  - name: watch
    states:
      - name: a
        transitions:
          - {when: {contact: [b0, floor]}, to: b}
      - name: b
        transitions:
          - {when: {after: 0.05}, to: a}
