# A small scene for the command-line tests: two bodies in flight over a floor.
guidesim: 1
name: small
duration: 0.5
fps: 10
render: {width: 96, height: 64, samples: 2}
camera: {position: [0, 2, 8], look_at: [0, 1, 0]}
materials:
  red: {color: "#cc3333", specular: 0.4, shininess: 48}
  floor: {color: "#dddddd", checker: {color: "#999999", size: 1.0}}
bodies:
  - name: floor
    type: static
    shape: {plane: {normal: [0, 1, 0], offset: 0}}
    material: floor
  - name: ball
    shape: {sphere: {radius: 0.4}}
    position: [-1, 1, 0]
    velocity: [1, 3, 0]
    material: red
  - name: brick
    shape: {box: {size: [0.6, 0.3, 0.4]}}
    mass: 2
    position: [1, 1.5, 0]
    angular_velocity: [90, 200, 30]
