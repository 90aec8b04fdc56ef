# The tennis-racket theorem (Dzhanibekov effect): in zero gravity, a T-handle spun about its
# intermediate principal axis flips over every few seconds while its angular momentum stays
# fixed. The gyroscopic term of Euler's equations does all of it.
guidesim: 1
name: tumbling
duration: 8.0
fps: 30
gravity: [0, 0, 0]
render:
  background: {top: "#1b2233", bottom: "#3a4866"}
camera:
  position: [0, 0.6, 4]
  look_at: [0, 0, 0]
  fov: 40
lights:
  - {type: ambient, color: "#ffffff", intensity: 0.35}
  - {type: directional, direction: [-0.3, -0.6, -1], color: "#ffffff", intensity: 1.0, shadows: false}
  - {type: point, position: [1.5, 2, 2], color: "#ffe2c0", intensity: 6}
materials:
  steel: {color: "#c0c6cf", specular: 0.8, shininess: 96}
  orange: {color: "#e76f2a", specular: 0.5, shininess: 48}
bodies:
  - name: handle
    shape:
      compound:
        - {shape: {cylinder: {radius: 0.05, length: 1.0}}, position: [0, 0, 0]}
        - {shape: {cylinder: {radius: 0.06, length: 0.8}}, position: [0, 0.5, 0], rotation: {axis: [0, 0, 1], angle: 90}}
        - {shape: {sphere: {radius: 0.1}}, position: [0, -0.5, 0]}
    material: orange
    # About the crossbar direction X, the intermediate principal axis,
    # with a small perturbation that grows into the flip.
    angular_velocity: [300, 2, 0.5]
