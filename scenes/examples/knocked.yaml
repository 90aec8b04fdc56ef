# A body knocked off its path by a thrown ball, that comes back: the collision deflects it
# (the sensor does not cancel sudden actions), its target waits while it is too far, then it
# returns to its path and carries on.
guidesim: 1
name: knocked
duration: 6.0
render: {overlay: [paths, targets, trails, forces]}
camera: {position: [-1, 8, 8], look_at: [0, 1.2, -1]}
materials:
  floor: {color: "#e2ddd2", checker: {color: "#bfb8a8", size: 1.0}}
  bird: {color: "#3d5a98", specular: 0.5, shininess: 48}
  stone: {color: "#6b6b6b", specular: 0.3, shininess: 16}
bodies:
  - name: floor
    type: static
    shape: {plane: {}}
    material: floor
  - name: bird
    shape: {sphere: {radius: 0.25}}
    mass: 2
    position: [-6, 2, 0]
    material: bird
    actuators:
      translation:
        max_force: 60
        alpha: 0.1
        basic_distance: 0.5
        keys: [[-6, 2, 0], [-2, 2.3, 0], [2, 2.3, 0], [6, 2, 0]]
  - name: stone
    shape: {sphere: {radius: 0.18}}
    density: 3000
    spawn_time: 1.5
    position: [-1.37, 2.05, 5]
    velocity: [0, 3, -10]
    material: stone
