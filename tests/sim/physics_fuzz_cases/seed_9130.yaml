# failed: energy from nowhere at t = 0.18 s: 300.284 J, started with 257.123 J
# half b0 0.0333436
# half b1 0.0612436
# half b2 0.0371695
# half b3 0.186817
# half b4 0.0955279
# physics fuzz, seed 9130
guidesim: 1
name: fuzz
duration: 3
fps: 10
bodies:
  - {name: floor, type: static, shape: {plane: {}}}
  - {name: bumps, type: static, shape: {mesh: {file: floor_bumps.obj, collision: mesh}}, position: [0, 0.001, 0]}
  - name: b0
    shape: {capsule: {radius: 0.0333436, length: 0.129956}}
    mass: 0.11606
    position: [-0.9, 0.802293, -0.45]
    rotation: {axis: [-0.505533, 0.851212, 0.977021], angle: 25.8956}
    velocity: [3.25588, -4.08472, 0.637306]
    angular_velocity: [-162.677, 82.4205, -49.9023]
    friction: 0.456499
    restitution: 0.709464
  - name: b1
    shape: {box: {size: [0.29578, 0.231802, 0.196245]}}
    mass: 1.11206
    position: [0, 2.39595, -0.45]
    rotation: {axis: [0.901564, -0.485713, 0.831341], angle: 88.4002}
    velocity: [0.42333, -5.70669, 1.37817]
    angular_velocity: [-265.528, -62.4563, 325.047]
    friction: 0.936993
    restitution: 0.115509
    deformable: {thickness: 0.0368789, stiffness: 2.38327e+06, damping: 0.95508}
  - name: b2
    shape: {mesh: {file: cube.obj, scale: [0.0743391, 0.0743391, 0.0743391]}}
    mass: 0.18767
    position: [0.9, 1.15171, -0.45]
    rotation: {axis: [0.748131, 0.964637, 0.814309], angle: 132.179}
    velocity: [-1.83345, -2.55165, -1.57121]
    angular_velocity: [-250.088, 229.228, 164.295]
    friction: 0.2689
    restitution: 0.165181
  - name: b3
    shape: {mesh: {file: cube.obj, scale: [0.373633, 0.373633, 0.373633]}}
    mass: 9.68394
    position: [-0.9, 0.989779, 0.45]
    rotation: {axis: [-0.555267, -0.0782175, 0.113803], angle: 45.6229}
    velocity: [3.47823, -2.19528, -2.27228]
    angular_velocity: [174.95, -98.4645, -59.1167]
    friction: 0.121064
    restitution: 0.388787
  - name: b4
    shape: {sphere: {radius: 0.155075}}
    mass: 0.102697
    position: [0, 1.64334, 0.45]
    rotation: {axis: [0.728032, -0.864585, 0.709369], angle: 90.0695}
    velocity: [2.69608, -2.54746, 3.82452]
    angular_velocity: [-326.375, -255.612, -277.872]
    friction: 0.373612
    restitution: 0.827206
    deformable: {thickness: 0.0595468, stiffness: 7.62613e+08, damping: 0.27081}
joints:
  - {type: hinge, bodies: [b0, b1], anchor: [-0.45, 2.8, -0.45], axis: [0, 0, 1]}
scripts:
  - name: watch
    states:
      - name: a
        transitions:
          - {when: {contact: [b0, floor]}, to: b}
      - name: b
        transitions:
          - {when: {after: 0.05}, to: a}
