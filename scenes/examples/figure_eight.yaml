# A figure-eight loop: a Cardinal spline through eight keys, closed with `loop`, flown by a
# guided ball that also turns to follow its rotation keys. The target keeps the basic distance
# ahead; the speed settles near alpha * basic_distance / timestep = 0.2 * 0.5 / 0.02 = 5 m/s
# where the path is straight, and drops in the turns.
guidesim: 1
name: figure_eight
duration: 10.0
render: {overlay: [paths, targets, trails, forces]}
camera: {position: [0, 7, 9], look_at: [0, 2, 0], fov: 40}
materials:
  floor: {color: "#dfe6ea", checker: {color: "#b6c3cc", size: 1.0}}
  body: {color: "#2a9d8f", specular: 0.5, shininess: 48}
bodies:
  - name: floor
    type: static
    shape: {plane: {}}
    material: floor
  - name: glider
    shape: {box: {size: [0.6, 0.15, 0.3]}}
    mass: 2
    position: [0, 2, 0]
    material: body
    actuators:
      translation:
        max_force: 60
        alpha: 0.2
        basic_distance: 0.5
        loop: true
        keys: [[0, 2, 0], [2, 2.4, -1.6], [4, 2, 0], [2, 1.6, 1.6], [0, 2, 0], [-2, 2.4, -1.6], [-4, 2, 0], [-2, 1.6, 1.6]]
      rotation:
        max_torque: 2
        basic_angle: 15
        loop: true
        keys:
          - {axis: [0, 1, 0], angle: 45}
          - {axis: [0, 1, 0], angle: -45}
          - {axis: [0, 1, 0], angle: -135}
          - {axis: [0, 1, 0], angle: -225}   # -90 more (keys about one axis turn as written)
