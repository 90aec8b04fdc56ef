# failed: energy from nowhere at t = 0.18 s: 13.7763 J, started with 11.8454 J
# half b0 0.0744517
# half b1 0.133769
# physics fuzz, seed 179, its flesh made 3.3 times stiffer (2e9 N/m^3)
# fixed: the box's corner pressed the cylinder's rim, where the side's graph saw no S; the pressure then did work (lib/deform/contact.cpp, SidePatch)
guidesim: 1
name: fuzz
duration: 3
fps: 10
bodies:
  - {name: floor, type: static, shape: {plane: {}}}
  - {name: step, type: static, shape: {box: {size: [1.44149, 0.137437, 0.551389]}}, position: [0.535724, 0, -0.123939]}
  - name: b0
    shape: {box: {size: [0.313268, 0.170698, 0.200105]}}
    mass: 0.329558
    position: [-0.9, 1.24027, -0.45]
    rotation: {axis: [0.972501, -0.296742, 0.164384], angle: 124.495}
    velocity: [2.53531, -2.02725, -1.58503]
    angular_velocity: [174.017, -230.33, 32.5829]
    friction: 0.567182
    restitution: 0.372403
    deformable: {thickness: 0.0108974, stiffness: 2e+09, damping: 0.41408}
  - name: b1
    shape: {cylinder: {radius: 0.223519, length: 0.267537}}
    mass: 0.338282
    position: [0, 0.918331, -0.45]
    rotation: {axis: [-0.697542, 0.511772, 0.279581], angle: 51.1777}
    velocity: [-1.58446, 1.25851, -3.22306]
    angular_velocity: [22.269, -313.318, 163.648]
    friction: 0.830924
    restitution: 0.817444
scripts:
  - name: watch
    states:
      - name: a
        transitions:
          - {when: {contact: [b0, floor]}, to: b}
      - name: b
        transitions:
          - {when: {after: 0.05}, to: a}
