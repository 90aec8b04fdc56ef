# failed: overlap 0.01976 m of floor and b0 at t = 2 s, over 0.25 of 0.03372 m
# half b0 0.0337167
# half b1 0.127912
# half b2 0.17696
# half b3 0.185663
# half b4 0.268873
# half b5 0.0363847
# physics fuzz, seed 2
guidesim: 1
name: fuzz
duration: 3
fps: 10
bodies:
  - {name: floor, type: static, shape: {plane: {}}}
  - name: b0
    shape: {box: {size: [0.213761, 0.0790393, 0.0674334]}}
    mass: 3.78569
    position: [-0.9, 1.22994, -0.45]
    rotation: {axis: [-0.734443, 0.606663, 0.971556], angle: 117.735}
    velocity: [3.98624, -5.39138, -2.39381]
    angular_velocity: [-83.6824, -103.333, 47.5]
    friction: 0.0706238
    restitution: 0.0515654
  - name: b1
    shape: {box: {size: [0.655834, 0.41164, 0.255824]}}
    mass: 0.697525
    position: [0, 1.54297, -0.45]
    rotation: {axis: [0.962186, -0.284006, 0.48309], angle: 31.6104}
    velocity: [0.701048, -2.61493, -1.29487]
    angular_velocity: [205.12, 21.9882, 130.178]
    friction: 0.118616
    restitution: 0.893761
  - name: b2
    shape: {box: {size: [0.61259, 0.35392, 0.523076]}}
    mass: 0.244939
    position: [0.9, 2.25522, -0.45]
    rotation: {axis: [0.441635, -0.698147, 0.119365], angle: 146.024}
    velocity: [-1.4015, -2.4823, -3.33466]
    angular_velocity: [-237.118, 12.8876, -323.667]
    friction: 0.818984
    restitution: 0.455847
  - name: b3
    shape: {sphere: {radius: 0.185663}}
    mass: 0.626928
    position: [-0.9, 2.0174, 0.45]
    rotation: {axis: [-0.941048, -0.767151, 0.959182], angle: 36.4043}
    velocity: [2.29849, -2.43473, 2.85748]
    angular_velocity: [156.487, -258.346, 31.6773]
    friction: 0.370881
    restitution: 0.145868
  - name: b4
    shape: {box: {size: [0.780195, 0.559444, 0.537747]}}
    mass: 3.57306
    position: [0, 1.24597, 0.45]
    rotation: {axis: [-0.374851, 0.930198, 0.405151], angle: 72.8205}
    velocity: [-1.23968, 0.325157, 1.99324]
    angular_velocity: [-142.21, 101.585, -3.9297]
    friction: 0.185125
    restitution: 0.0477226
  - name: b5
    shape: {capsule: {radius: 0.0696275, length: 0.240225}}
    mass: 1.97569
    position: [0.9, 1.62825, 0.45]
    rotation: {axis: [0.230644, -0.249101, 0.664622], angle: 15.7394}
    velocity: [1.05525, -2.53781, 1.89057]
    angular_velocity: [36.8803, 14.7606, 109.748]
    friction: 0.982647
    restitution: 0.0891242
    deformable: {thickness: 0.0332429, stiffness: 88298.9, damping: 0.812218}
scripts:
  - name: watch
    states:
      - name: a
        transitions:
          - {when: {contact: [b0, floor]}, to: b}
      - name: b
        transitions:
          - {when: {after: 0.05}, to: a}
