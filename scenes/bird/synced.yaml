# The bird (the paper, section 5.1) with its actuators in step (docs/guidance.md,
# "Synchronisation"): balls.yaml's flight and its three balls, but the wings beat in the body's
# sync group, two beats per key interval of the flight path, and the body's rotation keys
# follow its translation keys (sync: translation). Knocked back by a ball, the bird's wings slow
# with it, and the turns come where the path turns, not on a clock of their own.
guidesim: 1
name: bird_synced
duration: 8.0
timestep: 0.02
substeps: 10
fps: 30
render:
  background: {top: "#4f86c9", bottom: "#dde9f4"}
  shadows: true
# A camera in front of the middle of the path, turning to follow the bird (as bird.yaml).
camera: {position: [0.3, 4.0, 3.0], follow: body, fov: 36}
lights:
  - {type: ambient, color: "#dfe9ff", intensity: 0.35}
  - {type: directional, direction: [-0.3, -1, -0.45], color: "#fff3e0", intensity: 1.1, shadows: true}
materials:
  meadow: {color: "#9cbc74", specular: 0.02, shininess: 4, checker: {color: "#86a862", size: 1.0}}
  plumage: {color: "#7a4b2a", specular: 0.25, shininess: 24}
  feathers: {color: "#3b2618", specular: 0.15, shininess: 16}
  ball: {color: "#c8242b", specular: 0.6, shininess: 64}
  heavy: {color: "#3a3f47", specular: 0.5, shininess: 48}
bodies:
  - name: ground
    type: static
    shape: {plane: {normal: [0, 1, 0], offset: 0}}
    material: meadow

  # The body: 1 kg, 0.75 m from tail to beak along +X (its flight direction).
  - name: body
    shape:
      compound:
        - {shape: {capsule: {radius: 0.07, length: 0.3}}, rotation: {axis: [0, 0, 1], angle: 90}}
        - {shape: {sphere: {radius: 0.05}}, position: [0.2, 0.05, 0]}
    mass: 1.0
    position: [-7.5, 2.6, 0.6]
    visual: {mesh: {file: ../../assets/bird_body.obj}}
    material: plumage
    actuators:
      translation:
        # 2.5 times the whole bird's weight, 1.2 kg x 9.81 = 11.8 N (the wings hang on the body).
        max_force: 30
        alpha: 0.1
        basic_distance: 0.6          # cruise speed 0.1 x 0.6 / 0.02 = 3 m/s
        keys:                        # 15.5 m, a gentle climbing S-curve
          - [-7.5, 2.6, 0.6]
          - [-4.5, 2.6, 0.6]
          - [-1.0, 3.3, -0.6]
          - [2.5, 3.4, -0.6]
          - [5.5, 2.9, 0.4]
          - [7.5, 2.7, 0.6]
      rotation:
        max_torque: 3
        alpha: 0.1
        basic_angle: 3.6
        sync: translation            # rotation key i belongs to translation key i
        keys:                        # heading along the path, pitch, banking into the turns
          - {quaternion: [1.0000, 0.0000, 0.0000, 0.0000]}    # heading 0, pitch 0, level
          - {quaternion: [0.9883, -0.0811, 0.1175, 0.0537]}   # heading +14, pitch +5, bank left 10
          - {quaternion: [0.9856, 0.1089, 0.1256, 0.0303]}    # heading +14, pitch +5, bank right 12
          - {quaternion: [0.9892, 0.0895, -0.1150, -0.0160]}  # heading -13, pitch -3, bank right 10
          - {quaternion: [0.9883, -0.0359, -0.1366, -0.0578]} # heading -16, pitch -6, bank left 5
          - {quaternion: [0.9980, 0.0018, -0.0523, -0.0349]}  # heading -6, pitch -4, level

  # The wings: 0.1 kg slabs 0.2 x 0.02 x 0.5 m, inertia about the hinge
  # 0.1 x (0.02^2 + 0.5^2) / 12 + 0.1 x 0.25^2 = 0.0083 kg m^2. Keys about the hinge axis (X),
  # relative to the body: a positive angle lowers the right (+Z) wing and raises the left.
  - name: right_wing
    shape: {box: {size: [0.2, 0.02, 0.5]}}
    mass: 0.1
    position: [-7.48, 2.62, 0.935]
    visual: {mesh: {file: ../../assets/bird_wing.obj}}
    material: feathers
    actuators:
      rotation:
        max_torque: 1.5
        alpha: 0.45
        basic_angle: 18
        loop: true
        relative_to: body
        keys:
          - {axis: [1, 0, 0], angle: -40}   # up
          - {axis: [1, 0, 0], angle: 40}    # down
  - name: left_wing
    shape: {box: {size: [0.2, 0.02, 0.5]}}
    mass: 0.1
    position: [-7.48, 2.62, 0.265]
    # the same mesh, mirrored: turned half a turn about X (the wing is symmetric in y)
    visual: {mesh: {file: ../../assets/bird_wing.obj}, rotation: {axis: [1, 0, 0], angle: 180}}
    material: feathers
    actuators:
      rotation:
        max_torque: 1.5
        alpha: 0.45
        basic_angle: 18
        loop: true
        relative_to: body
        keys:
          - {axis: [1, 0, 0], angle: 40}    # up
          - {axis: [1, 0, 0], angle: -40}   # down

  # ball1: thrown at t = 1.20 s to meet the bird at t = 1.60 s at [-3.00, 2.89, 0.08] (where the bird is then)
  - name: ball1
    shape: {sphere: {radius: 0.1}}
    mass: 0.5
    spawn_time: 1.20
    position: [-0.500, 3.192, -1.419]
    velocity: [-6.250, 1.212, 3.750]
    restitution: 0.4
    material: ball
  # ball2: thrown at t = 2.60 s to meet the bird at t = 3.00 s at [0.69, 3.42, -0.72] (where the bird is then)
  - name: ball2
    shape: {sphere: {radius: 0.1}}
    mass: 0.5
    spawn_time: 2.60
    position: [3.195, 2.420, 0.779]
    velocity: [-6.250, 4.462, -3.750]
    restitution: 0.4
    material: ball
  # ball3: thrown at t = 3.90 s to meet the bird at t = 4.30 s at [4.23, 3.14, -0.05] (where the bird is then)
  - name: ball3
    shape: {sphere: {radius: 0.1}}
    mass: 0.5
    spawn_time: 3.90
    position: [6.232, 5.139, 0.554]
    velocity: [-5.000, -3.038, -1.500]
    restitution: 0.4
    material: ball

joints:
  # Hinges along the body's length at the wing roots, 8.5 cm either side of its axis.
  - {type: hinge, bodies: [body, right_wing], anchor: [-7.48, 2.62, 0.685], axis: [1, 0, 0], limits: [-50, 50]}
  - {type: hinge, bodies: [body, left_wing], anchor: [-7.48, 2.62, 0.515], axis: [1, 0, 0], limits: [-50, 50]}

sync_groups:
  - name: flight
    tolerance: 0.1                   # key units of the flight path (0.3 m of its 3.1 m intervals)
    members:
      - body
      - {body: right_wing, actuator: rotation, beats: 2}
      - {body: left_wing, actuator: rotation, beats: 2}
