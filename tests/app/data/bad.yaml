guidesim: 1
duration: 1
bodies:
  - name: ball
    shape: {sphere: {radius: -1}}
    colour: red
