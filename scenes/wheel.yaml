# A deformable wheel rolling and jumping on a bumpy floor (the paper's introduction: "a
# deformable wheel rolling and jumping on a bumpy floor"). The wheel is an implicit deformable
# cylinder: a rigid core (a cylinder shrunk by the tyre's thickness) under 8 cm of flesh, so
# its rest surface is a cylinder rounded by 8 cm. A translation actuator guides it along the
# track and over a jump; a rotation actuator spins it forward, a quarter turn per key. It
# squashes over every hump and on its landing.
guidesim: 1
name: wheel
duration: 5.0
timestep: 0.02
substeps: 10
fps: 30
render:
  background: {top: "#a9c4de", bottom: "#f1ebe0"}
camera:
  fov: 40
  follow: {body: wheel, offset: [0.6, 1.0, 4.2], smoothing: 0.25}
lights:
  - {type: ambient, color: "#ffffff", intensity: 0.3}
  - {type: directional, direction: [-0.4, -1, -0.5], color: "#fff3e0", intensity: 1.1, shadows: true}
materials:
  track: {color: "#c9b79c", specular: 0.05, shininess: 8, checker: {color: "#a8977c", size: 0.5}}
  tyre: {color: "#2d2d33", specular: 0.3, shininess: 24, checker: {color: "#d8b43a", size: 0.2}}
  ground: {color: "#7f9c6a", specular: 0.02, shininess: 4}
bodies:
  - name: ground
    type: static
    shape: {plane: {normal: [0, 1, 0], offset: -0.05}}
    material: ground
  - name: track
    type: static
    shape: {mesh: {file: ../assets/bumpy_track.obj, collision: mesh}}
    friction: 0.9
    material: track
  - name: wheel
    shape: {cylinder: {radius: 0.35, length: 0.3}}
    deformable: {thickness: 0.08, stiffness: 6.0e5, damping: 0.6}
    density: 400
    friction: 0.9
    position: [-6, 0.34, 0]
    rotation: {axis: [1, 0, 0], angle: 90}   # its axis (local Y) across the track, along Z
    material: tyre
    actuators:
      translation:
        max_force: 1400
        alpha: 0.15
        basic_distance: 0.5          # about 3.7 m/s
        keys:
          - [-6, 0.34, 0]
          - [-4, 0.34, 0]
          - [-2.4, 0.34, 0]
          - [-1.2, 0.36, 0]
          - [-0.3, 1, 0]
          - [0.5, 1.15, 0]
          - [1.2, 0.7, 0]
          - [1.7, 0.34, 0]
          - [3, 0.34, 0]
          - [4.5, 0.34, 0]
          - [6, 0.34, 0]
      rotation:
        max_torque: 120
        alpha: 0.15
        basic_angle: 76              # degrees: alpha x 76 deg / dt = 570 deg/s, about 10 rad/s, rolling at 3.7 m/s on a 0.35 m wheel
        keys:
          - {quaternion: [0.707107, 0.707107, 0.000000, 0.000000]}   # 0 degrees about -Z
          - {quaternion: [0.500000, 0.500000, -0.500000, -0.500000]}   # 90 degrees about -Z
          - {quaternion: [0.000000, 0.000000, -0.707107, -0.707107]}   # 180 degrees about -Z
          - {quaternion: [-0.500000, -0.500000, -0.500000, -0.500000]}   # 270 degrees about -Z
          - {quaternion: [-0.707107, -0.707107, -0.000000, -0.000000]}   # 360 degrees about -Z
          - {quaternion: [-0.500000, -0.500000, 0.500000, 0.500000]}   # 450 degrees about -Z
          - {quaternion: [-0.000000, -0.000000, 0.707107, 0.707107]}   # 540 degrees about -Z
          - {quaternion: [0.500000, 0.500000, 0.500000, 0.500000]}   # 630 degrees about -Z
          - {quaternion: [0.707107, 0.707107, 0.000000, 0.000000]}   # 720 degrees about -Z
          - {quaternion: [0.500000, 0.500000, -0.500000, -0.500000]}   # 810 degrees about -Z
          - {quaternion: [0.000000, 0.000000, -0.707107, -0.707107]}   # 900 degrees about -Z
          - {quaternion: [-0.500000, -0.500000, -0.500000, -0.500000]}   # 990 degrees about -Z
          - {quaternion: [-0.707107, -0.707107, -0.000000, -0.000000]}   # 1080 degrees about -Z
          - {quaternion: [-0.500000, -0.500000, 0.500000, 0.500000]}   # 1170 degrees about -Z
          - {quaternion: [-0.000000, -0.000000, 0.707107, 0.707107]}   # 1260 degrees about -Z
          - {quaternion: [0.500000, 0.500000, 0.500000, 0.500000]}   # 1350 degrees about -Z
          - {quaternion: [0.707107, 0.707107, 0.000000, 0.000000]}   # 1440 degrees about -Z
          - {quaternion: [0.500000, 0.500000, -0.500000, -0.500000]}   # 1530 degrees about -Z
          - {quaternion: [0.000000, 0.000000, -0.707107, -0.707107]}   # 1620 degrees about -Z
          - {quaternion: [-0.500000, -0.500000, -0.500000, -0.500000]}   # 1710 degrees about -Z
          - {quaternion: [-0.707107, -0.707107, -0.000000, -0.000000]}   # 1800 degrees about -Z
          - {quaternion: [-0.500000, -0.500000, 0.500000, 0.500000]}   # 1890 degrees about -Z
          - {quaternion: [-0.000000, -0.000000, 0.707107, 0.707107]}   # 1980 degrees about -Z
          - {quaternion: [0.500000, 0.500000, 0.500000, 0.500000]}   # 2070 degrees about -Z
          - {quaternion: [0.707107, 0.707107, 0.000000, 0.000000]}   # 2160 degrees about -Z
          - {quaternion: [0.500000, 0.500000, -0.500000, -0.500000]}   # 2250 degrees about -Z
