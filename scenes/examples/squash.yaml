# Three deformable balls of three stiffnesses dropped side by side from 1.5 m (issue 11): the
# same size, mass and damping, flesh 15 cm thick over a rigid core. The softest squashes to
# about 14 cm on landing (nearly all its flesh), the middle one to about 7 cm, the stiffest to
# about 3 cm: d_max = (3 m v0^2 / (2 pi k R))^(1/3), docs/physics.md.
guidesim: 1
name: squash
duration: 3.0
fps: 30
render:
  background: {top: "#b8c9dc", bottom: "#f3eee6"}
camera: {position: [0, 1.1, 4.6], look_at: [0, 0.55, 0], fov: 40}
lights:
  - {type: ambient, color: "#ffffff", intensity: 0.3}
  - {type: directional, direction: [-0.3, -1, -0.6], color: "#fff2de", intensity: 1.1, shadows: true}
materials:
  floor: {color: "#d8d0c4", specular: 0.05, shininess: 8, checker: {color: "#b7ac9c", size: 0.5}}
  soft: {color: "#e0533d", specular: 0.4, shininess: 40}
  medium: {color: "#e8b53a", specular: 0.4, shininess: 40}
  stiff: {color: "#3a78c2", specular: 0.4, shininess: 40}
bodies:
  - name: floor
    type: static
    shape: {plane: {}}
    material: floor
  - name: soft
    shape: {sphere: {radius: 0.3}}
    deformable: {thickness: 0.15, stiffness: 3.0e4, damping: 0.3}
    mass: 2
    position: [-0.9, 1.8, 0]
    material: soft
  - name: medium
    shape: {sphere: {radius: 0.3}}
    deformable: {thickness: 0.15, stiffness: 3.0e5, damping: 0.3}
    mass: 2
    position: [0, 1.8, 0]
    material: medium
  - name: stiff
    shape: {sphere: {radius: 0.3}}
    deformable: {thickness: 0.15, stiffness: 3.0e6, damping: 0.3}
    mass: 2
    position: [0.9, 1.8, 0]
    material: stiff
