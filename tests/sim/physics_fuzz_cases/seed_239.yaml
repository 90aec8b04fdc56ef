# failed: energy from nowhere at t = 0.24 s: 1301.22 J, started with 279.012 J
# half b0 0.143349
# half b1 0.0616788
# half b2 0.25488
# physics fuzz, seed 239
guidesim: 1
name: fuzz
duration: 3
fps: 10
bodies:
  - {name: floor, type: static, shape: {plane: {}}}
  - name: b0
    shape: {box: {size: [0.548899, 0.502545, 0.443239]}}
    mass: 16.8683
    position: [-0.9, 1.09355, -0.45]
    rotation: {axis: [-0.961676, 0.0614427, 0.500595], angle: 136.672}
    velocity: [-2.56577, 0.878425, 1.55539]
    angular_velocity: [-187.358, 51.7147, -41.8024]
    friction: 0.714387
    restitution: 0.47971
    deformable: {thickness: 0.0782706, stiffness: 5.20464e+06, damping: 0.477018}
  - name: b1
    shape: {sphere: {radius: 0.0616788}}
    mass: 0.119708
    position: [0, 1.68223, -0.45]
    rotation: {axis: [-0.733957, -0.194696, 0.141821], angle: 10.3471}
    velocity: [-0.219428, -2.26728, -3.30168]
    angular_velocity: [-132.648, -146.56, -290.802]
    friction: 0.513504
    restitution: 0.148984
  - name: b2
    shape: {cylinder: {radius: 0.322273, length: 0.579167}}
    mass: 0.215366
    position: [0.9, 1.61309, -0.45]
    rotation: {axis: [-0.138986, 0.572074, 0.872489], angle: 23.8487}
    velocity: [2.05531, -4.62315, -3.95621]
    angular_velocity: [11.3725, -281.581, 313.479]
    friction: 0.996395
    restitution: 0.794799
    deformable: {thickness: 0.0347031, stiffness: 2.98235e+07, damping: 0.601189}
scripts:
  - name: watch
    states:
      - name: a
        transitions:
          - {when: {contact: [b0, floor]}, to: b}
      - name: b
        transitions:
          - {when: {after: 0.05}, to: a}
