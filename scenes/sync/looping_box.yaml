# A box guided round a loop, facing along its path (face_path): no rotation keys, and no
# crabbing. The newcomer's case of issue 14: with rotation keys of its own (a yaw turning at
# its own basic angle) the box ends up flying sideways; face_path keeps its nose (+z) on the
# path's tangent at the target and banks it into the turns (docs/guidance.md, "Synchronisation").
guidesim: 1
name: looping_box
duration: 8
camera: {position: [0, 5.5, 8.5], look_at: [0, 1.2, 0]}
materials:
  orange: {color: "#e8743b"}
  floor: {color: "#8fb27c"}
bodies:
  - name: ground
    type: static
    shape: {plane: {normal: [0, 1, 0], offset: 0}}
    material: floor
  - name: box
    shape: {box: {size: [0.5, 0.3, 1.0]}}   # its long side along its nose, +z
    mass: 2
    material: orange
    position: [4, 1.5, 0]
    rotation: {axis: [0, 1, 0], angle: 180}  # nose along the path's start (-z at [4, 1.5, 0])
    actuators:
      translation:
        max_force: 60
        basic_distance: 0.6
        loop: true
        keys: [[4, 1.5, 0], [0, 2, -4], [-4, 1.5, 0], [0, 1, 4]]
      rotation:
        max_torque: 8
        basic_angle: 15
        face_path: {forward: [0, 0, 1], up: [0, 1, 0], bank: 0.6}
