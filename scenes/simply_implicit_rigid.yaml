# "Simply Implicit" (the paper, section 5.2): a ball enters a scene made of a shelf holding a
# set of toys, collides with each toy so that the toy falls to the floor, then goes away.
# The ball is guided along its path by a translation actuator of limited power; its path and
# speed change at each collision, and the sensor's compensation keeps it up against gravity.
# The rigid version: every body rigid. scenes/simply_implicit.yaml is the paper's animation,
# with the implicit deformable toys and ball.
guidesim: 1
name: simply_implicit_rigid
duration: 20.0
timestep: 0.02
substeps: 10
fps: 30
render:
  background: {top: "#9fb8d0", bottom: "#efe6da"}
camera: {position: [0.6, 2.3, 6.8], look_at: [0, 1.0, 0], fov: 42}
lights:
  - {type: ambient, color: "#ffffff", intensity: 0.3}
  - {type: directional, direction: [-0.35, -1, -0.55], color: "#fff1dc", intensity: 1.05, shadows: true}
  - {type: point, position: [2.5, 3.5, 3.0], color: "#ffe4c4", intensity: 6}
materials:
  floor: {color: "#d7cbb8", specular: 0.05, shininess: 8, checker: {color: "#b9aa92", size: 0.5}}
  wood: {color: "#8a5a36", specular: 0.15, shininess: 16}
  wall: {color: "#e9e2d6", specular: 0.02, shininess: 4}
  ball: {color: "#c8242b", specular: 0.7, shininess: 96}
  yellow: {color: "#f2c230", specular: 0.4, shininess: 32}
  blue: {color: "#2f6db5", specular: 0.4, shininess: 32}
  green: {color: "#3c9a4a", specular: 0.4, shininess: 32}
  purple: {color: "#7b4bb3", specular: 0.4, shininess: 32}
  orange: {color: "#ee7a2a", specular: 0.4, shininess: 32}
bodies:
  - name: floor
    type: static
    shape: {plane: {normal: [0, 1, 0], offset: 0}}
    material: floor
  - name: wall
    type: static
    shape: {box: {size: [9, 4, 0.1]}}
    position: [0, 2, -0.7]
    material: wall
  # The shelf: a plank on two brackets, fixed to the wall.
  - name: plank
    type: static
    shape: {box: {size: [5.6, 0.05, 0.95]}}
    position: [0, 1.2, -0.175]
    friction: 0.4
    material: wood
  - name: bracket_left
    type: static
    shape: {box: {size: [0.06, 0.3, 0.6]}}
    position: [-2.6, 1.025, -0.35]
    material: wood
  - name: bracket_right
    type: static
    shape: {box: {size: [0.06, 0.3, 0.6]}}
    position: [2.6, 1.025, -0.35]
    material: wood
  # The toys, standing on the plank (top at y = 1.225).
  - name: cube
    shape: {box: {size: [0.22, 0.22, 0.22]}}
    density: 250
    position: [-2.0, 1.335, 0.0]
    material: yellow
  - name: drum
    shape: {cylinder: {radius: 0.11, length: 0.3}}
    density: 250
    position: [-1.0, 1.375, 0.0]
    material: blue
  - name: cone
    shape: {mesh: {file: ../assets/cone.glb}}
    density: 250
    position: [0.0, 1.625, 0.0]
    material: green
  - name: pill
    shape: {capsule: {radius: 0.08, length: 0.22}}
    density: 250
    position: [1.0, 1.415, 0.0]
    material: purple
  - name: ring
    shape: {mesh: {file: ../assets/torus.ply, scale: 0.5}}
    density: 250
    position: [2.0, 1.5, 0.0]
    rotation: {axis: [1, 0, 0], angle: 90}
    material: orange
  # The ball: it weaves behind each toy and sweeps it off the front of the shelf.
  - name: ball
    shape: {sphere: {radius: 0.15}}
    density: 1000
    position: [-4.6, 2.0, -0.35]
    friction: 0.3
    restitution: 0.3
    material: ball
    actuators:
      translation:
        max_force: 260
        alpha: 0.15
        basic_distance: 0.2
        compensate: true
        keys:
          - [-4.6, 2.0, -0.35]
          - [-2.5, 1.43, -0.35]
          - [-2, 1.43, -0.35]
          - [-2, 1.43, 0.75]
          - [-1.5, 1.43, 0.75]
          - [-1.5, 1.43, -0.35]
          - [-1, 1.43, -0.35]
          - [-1, 1.43, 0.75]
          - [-0.5, 1.43, 0.75]
          - [-0.5, 1.43, -0.35]
          - [0, 1.43, -0.35]
          - [0, 1.43, 0.75]
          - [0.5, 1.43, 0.75]
          - [0.5, 1.43, -0.35]
          - [1, 1.43, -0.35]
          - [1, 1.43, 0.75]
          - [1.5, 1.43, 0.75]
          - [1.5, 1.43, -0.35]
          - [2, 1.43, -0.35]
          - [2, 1.43, 0.75]
          - [3.4, 1.9, 0.6]
          - [5.5, 2.8, 1.5]
