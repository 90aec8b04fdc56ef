# failed: overlap 0.007586 m of floor and b3 at t = 2.02 s, over 0.25 of 0.02022 m
# half b0 0.398497
# half b1 0.182931
# half b2 0.108282
# half b3 0.0202174
# half b4 0.0996891
# physics fuzz, seed 151
guidesim: 1
name: fuzz
duration: 3
fps: 10
bodies:
  - {name: floor, type: static, shape: {plane: {}}}
  - {name: bumps, type: static, shape: {mesh: {file: floor_bumps.obj, collision: mesh}}, position: [0, 0.001, 0]}
  - name: b0
    shape: {sphere: {radius: 0.398497}}
    mass: 0.648685
    position: [-0.9, 2.40776, -0.45]
    rotation: {axis: [-0.617506, -0.464233, 0.341974], angle: 144.81}
    velocity: [-0.190886, -2.75342, -3.32697]
    angular_velocity: [-100.586, -39.8809, 104.02]
    friction: 0.918378
    restitution: 0.131832
  - name: b1
    shape: {cylinder: {radius: 0.182931, length: 0.374872}}
    mass: 3.78921
    position: [0, 2.13232, -0.45]
    rotation: {axis: [0.809861, 0.324715, 0.939953], angle: 82.4721}
    velocity: [-3.75949, -1.6933, -2.43391]
    angular_velocity: [-280.049, -41.235, 69.5144]
    friction: 0.241112
    restitution: 0.0828726
  - name: b2
    shape: {capsule: {radius: 0.108282, length: 0.233073}}
    mass: 0.471134
    position: [0.9, 2.21364, -0.45]
    rotation: {axis: [0.0068162, -0.769888, 0.238326], angle: 164.427}
    velocity: [-0.510357, -4.30908, -2.61477]
    angular_velocity: [180.757, 225.018, 274.076]
    friction: 0.77342
    restitution: 0.306699
  - name: b3
    shape: {box: {size: [0.132906, 0.0404349, 0.085554]}}
    mass: 8.52212
    position: [-0.9, 2.48027, 0.45]
    rotation: {axis: [0.176361, 0.211263, 0.906078], angle: 151.258}
    velocity: [-0.136364, -5.62486, 3.6721]
    angular_velocity: [-165.213, -278.043, 345.707]
    friction: 0.825474
    restitution: 0.555491
  - name: b4
    shape: {cylinder: {radius: 0.220504, length: 0.199378}}
    mass: 1.90811
    position: [0, 1.66733, 0.45]
    rotation: {axis: [0.634662, 0.316569, 0.672867], angle: 117.659}
    velocity: [-1.88917, -0.916326, 1.54699]
    angular_velocity: [-112.739, 110.73, -147.314]
    friction: 0.693811
    restitution: 0.613103
scripts:
  - name: watch
    states:
      - name: a
        transitions:
          - {when: {contact: [b0, floor]}, to: b}
      - name: b
        transitions:
          - {when: {after: 0.05}, to: a}
