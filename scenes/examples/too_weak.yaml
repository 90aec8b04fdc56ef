# An actuator too weak to climb: max_force is below the body's weight (m g = 65.8 N for this
# 6.7 kg ball), so however the target pulls, the ball cannot rise to the path. Speed, and
# here failure, emerge from power. Compare with hover.yaml.
guidesim: 1
name: too_weak
duration: 4.0
render: {overlay: [paths, targets, forces]}
camera: {position: [0, 2.2, 6], look_at: [0, 1.4, 0]}
materials:
  floor: {color: "#dddddd", checker: {color: "#aaaaaa", size: 1.0}}
  ball: {color: "#888899", specular: 0.5, shininess: 64}
bodies:
  - name: floor
    type: static
    shape: {plane: {}}
    material: floor
  - name: ball
    shape: {sphere: {radius: 0.25}}
    density: 100
    position: [-1.5, 0.25, 0]
    material: ball
    actuators:
      translation:
        max_force: 5
        basic_distance: 0.4
        keys: [[-1.5, 0.25, 0], [-0.5, 1.8, 0], [1.0, 1.8, 0]]
