# No body has an actuator: the report says there is no guidance to report on.
guidesim: 1
name: unguided
duration: 0.5
fps: 10
bodies:
  - name: floor
    type: static
    shape: {plane: {}}
  - name: ball
    shape: {sphere: {radius: 0.4}}
    position: [0, 1, 0]
