# failed: overlap 0.03672 m of bumps and b2 at t = 2.02 s, over 0.25 of 0.0356 m
# half b0 0.145195
# half b1 0.152637
# half b2 0.0355971
# half b3 0.162692
# half b4 0.0540381
# physics fuzz, seed 164
guidesim: 1
name: fuzz
duration: 3
fps: 10
bodies:
  - {name: floor, type: static, shape: {plane: {}}}
  - {name: bumps, type: static, shape: {mesh: {file: floor_bumps.obj, collision: mesh}}, position: [0, 0.001, 0]}
  - name: b0
    shape: {mesh: {file: cube.obj, scale: [0.290391, 0.290391, 0.290391]}}
    mass: 0.345279
    position: [-0.9, 1.77743, -0.45]
    rotation: {axis: [0.144906, 0.649661, 0.144428], angle: 2.41312}
    velocity: [-3.99845, -1.81087, 2.42685]
    angular_velocity: [237.641, -226.684, -76.2212]
    friction: 0.241414
    restitution: 0.731879
  - name: b1
    shape: {cylinder: {radius: 0.277807, length: 0.305274}}
    mass: 6.14511
    position: [0, 1.07455, -0.45]
    rotation: {axis: [-0.639979, 0.558247, 0.437648], angle: 17.2249}
    velocity: [2.45222, 0.266021, -2.80874]
    angular_velocity: [-276.207, -103.987, 9.1412]
    friction: 0.706786
    restitution: 0.533379
  - name: b2
    shape: {capsule: {radius: 0.0355971, length: 0.0754625}}
    mass: 2.68979
    position: [0.9, 1.33601, -0.45]
    rotation: {axis: [0.470098, 0.272772, 0.495756], angle: 62.8453}
    velocity: [-0.92842, -3.80875, 2.12424]
    angular_velocity: [-149.852, -71.0199, -40.8081]
    friction: 0.376777
    restitution: 0.322972
  - name: b3
    shape: {box: {size: [0.586312, 0.373034, 0.325383]}}
    mass: 0.306903
    position: [-0.9, 1.83896, 0.45]
    rotation: {axis: [-0.321451, 0.633965, 0.425915], angle: 139.327}
    velocity: [0.114039, -2.73553, 3.69247]
    angular_velocity: [-261.779, 198.04, 222.465]
    friction: 0.871565
    restitution: 0.0583433
  - name: b4
    shape: {box: {size: [0.221058, 0.108076, 0.119563]}}
    mass: 0.116508
    position: [0, 2.34275, 0.45]
    rotation: {axis: [-0.902835, 0.369098, 0.184745], angle: 171.34}
    velocity: [-3.27798, -3.12617, -0.623257]
    angular_velocity: [-64.5482, 227.947, -12.7264]
    friction: 0.424277
    restitution: 0.552603
joints:
  - {type: ball, bodies: [b0, b1], anchor: [-0.45, 2.8, -0.45]}
scripts:
  - name: watch
    states:
      - name: a
        transitions:
          - {when: {contact: [b0, floor]}, to: b}
      - name: b
        transitions:
          - {when: {after: 0.05}, to: a}
