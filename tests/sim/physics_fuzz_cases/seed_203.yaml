# failed: energy from nowhere at t = 0.16 s: 399.116 J, started with 380.283 J
# half b0 0.0921268
# half b1 0.182875
# half b2 0.044435
# half b3 0.0802752
# physics fuzz, seed 203
guidesim: 1
name: fuzz
duration: 3
fps: 10
bodies:
  - {name: floor, type: static, shape: {plane: {}}}
  - name: b0
    shape: {mesh: {file: cube.obj, scale: [0.184254, 0.184254, 0.184254]}}
    mass: 0.527677
    position: [-0.9, 1.17, -0.45]
    rotation: {axis: [-0.487248, 0.187004, 0.285052], angle: 171.572}
    velocity: [0.487881, -3.71274, 2.14177]
    angular_velocity: [355.048, 236.292, 126.723]
    friction: 0.714744
    restitution: 0.700784
  - name: b1
    shape: {cylinder: {radius: 0.218878, length: 0.365751}}
    mass: 0.984405
    position: [0, 1.49502, -0.45]
    rotation: {axis: [-0.358346, -0.718232, 0.501678], angle: 32.0051}
    velocity: [-2.91382, 2.94045, -0.932126]
    angular_velocity: [236.522, -222.914, 340.731]
    friction: 0.787268
    restitution: 0.0816357
  - name: b2
    shape: {box: {size: [0.538357, 0.336398, 0.174035]}}
    mass: 14.5453
    position: [0.9, 0.824046, -0.45]
    rotation: {axis: [0.496423, -0.321999, 0.702104], angle: 48.1563}
    velocity: [-1.33015, -4.12941, 1.89102]
    angular_velocity: [-283.402, 172.502, -118.222]
    friction: 0.0767695
    restitution: 0.758239
    deformable: {thickness: 0.0425823, stiffness: 7.61548e+08, damping: 0.36898}
  - name: b3
    shape: {box: {size: [0.409557, 0.26007, 0.201286]}}
    mass: 1.82658
    position: [-0.9, 2.17513, 0.45]
    rotation: {axis: [0.120534, -0.577392, 0.928891], angle: 95.0357}
    velocity: [0.311506, -2.61477, -3.70463]
    angular_velocity: [-172.572, 77.6825, 46.9576]
    friction: 0.0802103
    restitution: 0.248722
    deformable: {thickness: 0.020368, stiffness: 2.21878e+08, damping: 0.530109}
scripts:
  - name: watch
    states:
      - name: a
        transitions:
          - {when: {contact: [b0, floor]}, to: b}
      - name: b
        transitions:
          - {when: {after: 0.05}, to: a}
