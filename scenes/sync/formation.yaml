# Three balls flying in formation, twice over, side by side (docs/guidance.md,
# "Synchronisation"). Each formation's middle ball is hit head-on by a thrown stone at about
# t = 2 s and knocked back. On the left (z < 0) the three are one sync group: the two that
# were not hit hold back until the third has come back, and the line re-forms. On the right
# (z > 0), the same three balls guided one by one: the hit ball stays behind for good.
guidesim: 1
name: formation
duration: 9.0
render: {overlay: [paths, trails]}
camera: {position: [0, 9, 8], look_at: [0, 1.2, 0], fov: 48}
materials:
  floor: {color: "#dfe6d6", checker: {color: "#c5d0b9", size: 1.0}}
  synced: {color: "#2f6fb0", specular: 0.5, shininess: 48}
  free: {color: "#c0392b", specular: 0.5, shininess: 48}
  stone: {color: "#555555", specular: 0.3, shininess: 16}
bodies:
  - name: floor
    type: static
    shape: {plane: {}}
    material: floor

  # The synchronised formation, z = -3.2, -2.4, -1.6.
  - name: left_a
    shape: {sphere: {radius: 0.2}}
    mass: 1
    position: [-7, 2, -3.2]
    material: synced
    actuators:
      translation:
        max_force: 25
        alpha: 0.1
        basic_distance: 0.5            # cruise speed 0.1 x 0.5 / 0.02 = 2.5 m/s
        keys: [[-7, 2, -3.2], [-3.5, 2.3, -3.2], [0, 2, -3.2], [3.5, 2.3, -3.2], [7, 2, -3.2]]
  - name: left_b
    shape: {sphere: {radius: 0.2}}
    mass: 1
    position: [-7, 2, -2.4]
    material: synced
    actuators:
      translation:
        max_force: 25
        alpha: 0.1
        basic_distance: 0.5
        keys: [[-7, 2, -2.4], [-3.5, 2.3, -2.4], [0, 2, -2.4], [3.5, 2.3, -2.4], [7, 2, -2.4]]
  - name: left_c
    shape: {sphere: {radius: 0.2}}
    mass: 1
    position: [-7, 2, -1.6]
    material: synced
    actuators:
      translation:
        max_force: 25
        alpha: 0.1
        basic_distance: 0.5
        keys: [[-7, 2, -1.6], [-3.5, 2.3, -1.6], [0, 2, -1.6], [3.5, 2.3, -1.6], [7, 2, -1.6]]

  # The free formation, z = 1.6, 2.4, 3.2: the same balls and paths, no group.
  - name: right_a
    shape: {sphere: {radius: 0.2}}
    mass: 1
    position: [-7, 2, 1.6]
    material: free
    actuators:
      translation:
        max_force: 25
        alpha: 0.1
        basic_distance: 0.5
        keys: [[-7, 2, 1.6], [-3.5, 2.3, 1.6], [0, 2, 1.6], [3.5, 2.3, 1.6], [7, 2, 1.6]]
  - name: right_b
    shape: {sphere: {radius: 0.2}}
    mass: 1
    position: [-7, 2, 2.4]
    material: free
    actuators:
      translation:
        max_force: 25
        alpha: 0.1
        basic_distance: 0.5
        keys: [[-7, 2, 2.4], [-3.5, 2.3, 2.4], [0, 2, 2.4], [3.5, 2.3, 2.4], [7, 2, 2.4]]
  - name: right_c
    shape: {sphere: {radius: 0.2}}
    mass: 1
    position: [-7, 2, 3.2]
    material: free
    actuators:
      translation:
        max_force: 25
        alpha: 0.1
        basic_distance: 0.5
        keys: [[-7, 2, 3.2], [-3.5, 2.3, 3.2], [0, 2, 3.2], [3.5, 2.3, 3.2], [7, 2, 3.2]]

  # The stones: thrown at t = 1.4 s from 4.2 m ahead of each middle ball, to meet it 0.6 s
  # later (ballistic: vy = 4.905 x 0.6 = 2.94 m/s brings it back to the ball's height).
  - name: stone_left
    shape: {sphere: {radius: 0.15}}
    mass: 1.5
    spawn_time: 1.4
    position: [2.02, 2.098, -2.4]
    velocity: [-7.0, 2.94, 0]
    restitution: 0.5
    material: stone
  - name: stone_right
    shape: {sphere: {radius: 0.15}}
    mass: 1.5
    spawn_time: 1.4
    position: [2.02, 2.098, 2.4]
    velocity: [-7.0, 2.94, 0]
    restitution: 0.5
    material: stone

sync_groups:
  - name: formation
    tolerance: 0.1                     # key units: 0.35 m of these 3.5 m key intervals
    members: [left_a, left_b, left_c]
