# Hovering under gravity: a ball guided to a point in the air. The sensor (paper 4.2) learns
# that gravity lasts and the actuator cancels it, so the ball settles on its last key instead
# of sagging below it.
guidesim: 1
name: hover
duration: 4.0
render: {overlay: [paths, targets, trails, forces]}
camera: {position: [0, 2.2, 6], look_at: [0, 1.6, 0]}
materials:
  floor: {color: "#dddddd", checker: {color: "#aaaaaa", size: 1.0}}
  ball: {color: "#cc3333", specular: 0.5, shininess: 64}
bodies:
  - name: floor
    type: static
    shape: {plane: {}}
    material: floor
  - name: ball
    shape: {sphere: {radius: 0.25}}
    mass: 2
    position: [-1.5, 0.25, 0]
    material: ball
    actuators:
      translation:
        max_force: 60
        basic_distance: 0.4
        keys: [[-1.5, 0.25, 0], [-0.5, 1.8, 0], [1.0, 1.8, 0]]
