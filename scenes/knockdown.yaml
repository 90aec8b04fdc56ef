# Thrown balls knock down a wall of boxes on a bumpy triangle-mesh floor: contacts,
# friction, restitution, mesh shapes (the floor, a torus and a cone collide as their hulls)
# and spawn_time (each ball appears, already flying, at its time).
guidesim: 1
name: knockdown
duration: 4.0
fps: 30
render:
  background: {top: "#7ea7d8", bottom: "#e6eef6"}
camera: {position: [7, 3.2, 9], look_at: [0, 0.9, 0], fov: 40}
lights:
  - {type: ambient, color: "#ffffff", intensity: 0.3}
  - {type: directional, direction: [-0.5, -1, -0.4], color: "#fff3e0", intensity: 1.1, shadows: true}
materials:
  ground: {color: "#d9d4c7", specular: 0.05, shininess: 8, checker: {color: "#bdb6a6", size: 1.0}}
  brick: {color: "#b5543a", specular: 0.15, shininess: 16}
  brick2: {color: "#c9774f", specular: 0.15, shininess: 16}
  ball: {color: "#2f4f8f", specular: 0.6, shininess: 64}
  toy: {color: "#e0b43c", specular: 0.5, shininess: 48}
bodies:
  - name: ground
    type: static
    shape: {mesh: {file: ../assets/floor_bumps.obj, collision: mesh}}
    material: ground
  - name: brick0
    shape: {box: {size: [0.48, 0.3, 0.3]}}
    density: 600
    friction: 0.6
    restitution: 0.05
    position: [-1, 0.21, 0]
    material: brick2
  - name: brick1
    shape: {box: {size: [0.48, 0.3, 0.3]}}
    density: 600
    friction: 0.6
    restitution: 0.05
    position: [-0.5, 0.21, 0]
    material: brick
  - name: brick2
    shape: {box: {size: [0.48, 0.3, 0.3]}}
    density: 600
    friction: 0.6
    restitution: 0.05
    position: [0, 0.21, 0]
    material: brick2
  - name: brick3
    shape: {box: {size: [0.48, 0.3, 0.3]}}
    density: 600
    friction: 0.6
    restitution: 0.05
    position: [0.5, 0.21, 0]
    material: brick
  - name: brick4
    shape: {box: {size: [0.48, 0.3, 0.3]}}
    density: 600
    friction: 0.6
    restitution: 0.05
    position: [1, 0.21, 0]
    material: brick2
  - name: brick5
    shape: {box: {size: [0.48, 0.3, 0.3]}}
    density: 600
    friction: 0.6
    restitution: 0.05
    position: [-0.75, 0.51, 0]
    material: brick
  - name: brick6
    shape: {box: {size: [0.48, 0.3, 0.3]}}
    density: 600
    friction: 0.6
    restitution: 0.05
    position: [-0.25, 0.51, 0]
    material: brick2
  - name: brick7
    shape: {box: {size: [0.48, 0.3, 0.3]}}
    density: 600
    friction: 0.6
    restitution: 0.05
    position: [0.25, 0.51, 0]
    material: brick
  - name: brick8
    shape: {box: {size: [0.48, 0.3, 0.3]}}
    density: 600
    friction: 0.6
    restitution: 0.05
    position: [0.75, 0.51, 0]
    material: brick2
  - name: brick9
    shape: {box: {size: [0.48, 0.3, 0.3]}}
    density: 600
    friction: 0.6
    restitution: 0.05
    position: [-1, 0.81, 0]
    material: brick2
  - name: brick10
    shape: {box: {size: [0.48, 0.3, 0.3]}}
    density: 600
    friction: 0.6
    restitution: 0.05
    position: [-0.5, 0.81, 0]
    material: brick
  - name: brick11
    shape: {box: {size: [0.48, 0.3, 0.3]}}
    density: 600
    friction: 0.6
    restitution: 0.05
    position: [0, 0.81, 0]
    material: brick2
  - name: brick12
    shape: {box: {size: [0.48, 0.3, 0.3]}}
    density: 600
    friction: 0.6
    restitution: 0.05
    position: [0.5, 0.81, 0]
    material: brick
  - name: brick13
    shape: {box: {size: [0.48, 0.3, 0.3]}}
    density: 600
    friction: 0.6
    restitution: 0.05
    position: [1, 0.81, 0]
    material: brick2
  - name: brick14
    shape: {box: {size: [0.48, 0.3, 0.3]}}
    density: 600
    friction: 0.6
    restitution: 0.05
    position: [-0.75, 1.11, 0]
    material: brick
  - name: brick15
    shape: {box: {size: [0.48, 0.3, 0.3]}}
    density: 600
    friction: 0.6
    restitution: 0.05
    position: [-0.25, 1.11, 0]
    material: brick2
  - name: brick16
    shape: {box: {size: [0.48, 0.3, 0.3]}}
    density: 600
    friction: 0.6
    restitution: 0.05
    position: [0.25, 1.11, 0]
    material: brick
  - name: brick17
    shape: {box: {size: [0.48, 0.3, 0.3]}}
    density: 600
    friction: 0.6
    restitution: 0.05
    position: [0.75, 1.11, 0]
    material: brick2
  - name: torus
    shape: {mesh: {file: ../assets/torus.ply}}
    position: [-1.8, 0.4, 0.8]
    material: toy
  - name: cone
    shape: {mesh: {file: ../assets/cone.glb}}
    position: [1.6, 0.5, 0.7]
    material: toy
  - name: ball1
    shape: {sphere: {radius: 0.25}}
    density: 3000
    spawn_time: 0.5
    position: [5, 1.2, 1.0]
    velocity: [-9, 1.5, -1.6]
    restitution: 0.4
    material: ball
  - name: ball2
    shape: {sphere: {radius: 0.25}}
    density: 3000
    spawn_time: 1.6
    position: [5, 1.6, 0.3]
    velocity: [-10, 1.0, -0.3]
    restitution: 0.4
    material: ball
