# failed: overlap 0.0385 m of bumps and b3 at t = 2.66 s, over 0.25 of 0.03804 m
# half b0 0.137459
# half b1 0.32739
# half b2 0.0738636
# half b3 0.0380442
# half b4 0.090278
# half b5 0.0605361
# physics fuzz, seed 222
guidesim: 1
name: fuzz
duration: 3
fps: 10
bodies:
  - {name: floor, type: static, shape: {plane: {}}}
  - {name: bumps, type: static, shape: {mesh: {file: floor_bumps.obj, collision: mesh}}, position: [0, 0.001, 0]}
  - name: b0
    shape: {mesh: {file: cube.obj, scale: [0.274918, 0.274918, 0.274918]}}
    mass: 0.623842
    position: [-0.9, 1.27347, -0.45]
    rotation: {axis: [0.153261, 0.0805751, 0.12901], angle: 136.997}
    velocity: [-2.01172, -0.973455, -3.38951]
    angular_velocity: [240.074, -343.408, -226.564]
    friction: 0.907296
    restitution: 0.0863047
  - name: b1
    shape: {sphere: {radius: 0.32739}}
    mass: 0.148691
    position: [0, 1.09351, -0.45]
    rotation: {axis: [-0.696902, -0.917426, 0.264875], angle: 28.6567}
    velocity: [3.57539, -1.90488, -2.54527]
    angular_velocity: [-141.875, 79.1924, 346.911]
    friction: 0.179959
    restitution: 0.0954607
  - name: b2
    shape: {box: {size: [0.287278, 0.244856, 0.260487]}}
    mass: 4.79288
    position: [0.9, 1.9969, -0.45]
    rotation: {axis: [-0.902752, 0.138827, 0.2802], angle: 166.471}
    velocity: [1.40651, -5.32043, 0.761096]
    angular_velocity: [-304.63, -39.4579, -32.1483]
    friction: 0.0683393
    restitution: 0.190091
    deformable: {thickness: 0.0485642, stiffness: 347145, damping: 0.654498}
  - name: b3
    shape: {capsule: {radius: 0.0380442, length: 0.174642}}
    mass: 9.31251
    position: [-0.9, 1.9761, 0.45]
    rotation: {axis: [0.866089, 0.739101, 0.199395], angle: 108.741}
    velocity: [0.688159, -2.49213, 3.51482]
    angular_velocity: [-18.5424, 89.7395, 177.154]
    friction: 0.235518
    restitution: 0.650058
  - name: b4
    shape: {cylinder: {radius: 0.115948, length: 0.203871}}
    mass: 0.163374
    position: [0, 1.05746, 0.45]
    rotation: {axis: [0.539543, 0.628953, 0.132978], angle: 94.2043}
    velocity: [0.874785, -3.35989, 1.30466]
    angular_velocity: [335.927, -34.2756, 104.118]
    friction: 0.855397
    restitution: 0.844071
    deformable: {thickness: 0.0116573, stiffness: 1.95415e+08, damping: 0.982691}
  - name: b5
    shape: {capsule: {radius: 0.102826, length: 0.395077}}
    mass: 9.05945
    position: [0.9, 1.4678, 0.45]
    rotation: {axis: [-0.212494, -0.815403, 0.203108], angle: 20.6865}
    velocity: [0.297458, -3.55312, 1.75397]
    angular_velocity: [83.576, 275.845, -45.8147]
    friction: 0.815887
    restitution: 0.383144
    deformable: {thickness: 0.0422899, stiffness: 24317.7, damping: 0.939234}
scripts:
  - name: watch
    states:
      - name: a
        transitions:
          - {when: {contact: [b0, floor]}, to: b}
      - name: b
        transitions:
          - {when: {after: 0.05}, to: a}
