# A relay of three balls on the floor, run by a script (docs/guidance.md, "Scripts"). The
# striker is guided into the runner; the contact starts the runner's actuator on its own
# path, and sends the striker home on a new one (set_path). The anchor waits until the runner's
# target has reached its last key, then runs its leg, faster (set). simulate --events-csv
# lists the transitions.
guidesim: 1
name: relay
duration: 9.0
render: {overlay: [paths, targets, trails]}
camera: {position: [0, 6.5, 6.5], look_at: [0, 0, 0.6], fov: 50}
materials:
  floor: {color: "#e2ddd2", checker: {color: "#bfb8a8", size: 1.0}}
  striker: {color: "#c0392b", specular: 0.5, shininess: 48}
  runner: {color: "#2f6fb0", specular: 0.5, shininess: 48}
  anchor: {color: "#2e9b57", specular: 0.5, shininess: 48}
bodies:
  - name: floor
    type: static
    shape: {plane: {}}
    material: floor
  - name: striker
    shape: {sphere: {radius: 0.2}}
    mass: 1
    position: [-5, 0.2, 1]
    material: striker
    actuators:
      translation:
        max_force: 15
        alpha: 0.1
        basic_distance: 0.4
        keys: [[-5, 0.2, 1], [-3.5, 0.2, 0.4], [-1.5, 0.2, 0]]   # through the runner's place
  - name: runner
    shape: {sphere: {radius: 0.2}}
    mass: 1
    position: [-1.2, 0.2, 0]
    material: runner
    actuators:
      translation:
        enabled: false                 # the script starts it
        max_force: 15
        alpha: 0.1
        basic_distance: 0.4
        keys: [[-1.2, 0.2, 0], [0.5, 0.2, -1.2], [2.5, 0.2, -1.5], [4, 0.2, -0.5]]
  - name: anchor
    shape: {sphere: {radius: 0.2}}
    mass: 1
    position: [4.6, 0.2, -0.2]
    material: anchor
    actuators:
      translation:
        enabled: false
        max_force: 15
        alpha: 0.1
        basic_distance: 0.3
        keys: [[4.6, 0.2, -0.2], [5, 0.2, 1.5], [3, 0.2, 2.8], [0.5, 0.2, 2.5]]

scripts:
  - name: relay
    states:
      - name: approach
        transitions:
          - {when: {contact: [striker, runner]}, to: first_leg}
      - name: first_leg
        enter:
          - {enable: runner}
          - {set_path: {body: striker, keys: [[-1.6, 0.2, 0.1], [-3.5, 0.2, 1.2], [-5, 0.2, 1]]}}
        transitions:
          - {when: {key_reached: {body: runner, key: 3}}, to: second_leg}
      - name: second_leg
        enter:
          - {enable: anchor}
          - {set: {body: anchor, basic_distance: 0.5, max_force: 20}}
        transitions:
          - {when: {path_end: anchor}, to: finished}
      - name: finished
