# failed: energy from nowhere at t = 1.26 s: 19.7967 J, started with 16.6313 J
# half b0 0.0493185
# half b1 0.0780971
# half b2 0.141559
# physics fuzz, seed 228
guidesim: 1
name: fuzz
duration: 3
fps: 10
bodies:
  - {name: floor, type: static, shape: {plane: {}}}
  - {name: step, type: static, shape: {box: {size: [1.06198, 0.1006, 0.610498]}}, position: [-0.238306, 0, -0.766938]}
  - name: b0
    shape: {capsule: {radius: 0.0557717, length: 0.174308}}
    mass: 0.119757
    position: [-0.9, 2.27526, -0.45]
    rotation: {axis: [0.977004, -0.963827, 0.661213], angle: 165.326}
    velocity: [1.42067, -3.36211, -3.92925]
    angular_velocity: [278.651, -89.1366, -151.749]
    friction: 0.901424
    restitution: 0.850943
    deformable: {thickness: 0.00645324, stiffness: 74332.8, damping: 0.296713}
  - name: b1
    shape: {cylinder: {radius: 0.102822, length: 0.263783}}
    mass: 0.139783
    position: [0, 1.98241, -0.45]
    rotation: {axis: [-0.581919, 0.276261, 0.757135], angle: 41.552}
    velocity: [-0.765189, 2.19566, 1.66337]
    angular_velocity: [-259.066, 213.338, -42.304]
    friction: 0.310122
    restitution: 0.887074
    deformable: {thickness: 0.0247252, stiffness: 1.24e+06, damping: 0.0986247}
  - name: b2
    shape: {cylinder: {radius: 0.187525, length: 0.448604}}
    mass: 0.277513
    position: [0.9, 2.13722, -0.45]
    rotation: {axis: [0.654283, -0.435551, 0.610815], angle: 122.648}
    velocity: [-2.46652, -0.768295, 3.79945]
    angular_velocity: [-301.928, -333.34, -46.1765]
    friction: 0.920899
    restitution: 0.619808
    deformable: {thickness: 0.0459658, stiffness: 1.56652e+08, damping: 0.847694}
scripts:
  - name: watch
    states:
      - name: a
        transitions:
          - {when: {contact: [b0, floor]}, to: b}
      - name: b
        transitions:
          - {when: {after: 0.05}, to: a}
