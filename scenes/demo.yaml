# The demo: five bodies thrown up from the same height, spinning as they fly; they land on
# the floor, bounce, tumble and come to rest.
guidesim: 1
name: demo
duration: 4.0
timestep: 0.02
substeps: 10
fps: 30
render:
  width: 1280
  height: 720
  samples: 4
  background: {top: "#6f9fd8", bottom: "#dce8f4"}
  shadows: true
camera:
  position: [0, 2.6, 12]
  look_at: [0, 1.2, 0]
  fov: 45
lights:
  - {type: ambient, color: "#ffffff", intensity: 0.3}
  - {type: directional, direction: [-0.45, -1, -0.35], color: "#fff4e6", intensity: 1.1, shadows: true}
materials:
  floor: {color: "#e4e0d8", specular: 0.05, shininess: 8, checker: {color: "#b9b4aa", size: 1.0}}
  red: {color: "#d23c32", specular: 0.5, shininess: 64}
  gold: {color: "#e8b53a", specular: 0.6, shininess: 48}
  teal: {color: "#2a9d8f", specular: 0.4, shininess: 32}
  blue: {color: "#3d5a98", specular: 0.4, shininess: 32}
  grey: {color: "#8d99ae", specular: 0.7, shininess: 96}
bodies:
  - name: floor
    type: static
    shape: {plane: {normal: [0, 1, 0], offset: 0}}
    material: floor
  - name: ball
    shape: {sphere: {radius: 0.45}}
    position: [-4.5, 1.0, 0]
    velocity: [0.8, 6.0, 0]
    restitution: 0.7
    material: red
  - name: brick
    shape: {box: {size: [1.0, 0.5, 0.7]}}
    position: [-2.2, 1.0, 0.5]
    velocity: [0.4, 6.0, -0.2]
    angular_velocity: [40, 160, 90]
    material: gold
  - name: pill
    shape: {capsule: {radius: 0.25, length: 0.9}}
    position: [0, 1.0, 0]
    velocity: [0, 6.0, 0.2]
    angular_velocity: [0, 30, 240]
    material: teal
  - name: drum
    shape: {cylinder: {radius: 0.4, length: 0.6}}
    rotation: {axis: [1, 0, 0], angle: 30}
    position: [2.2, 1.0, -0.5]
    velocity: [-0.4, 6.0, 0.3]
    angular_velocity: [200, 20, 0]
    material: blue
  - name: dumbbell
    shape:
      compound:
        - {shape: {cylinder: {radius: 0.07, length: 1.1}}, rotation: {axis: [0, 0, 1], angle: 90}}
        - {shape: {sphere: {radius: 0.25}}, position: [-0.6, 0, 0]}
        - {shape: {sphere: {radius: 0.25}}, position: [0.6, 0, 0]}
    position: [4.5, 1.0, 0]
    velocity: [-0.8, 6.0, 0]
    angular_velocity: [0, 60, 180]
    material: grey
