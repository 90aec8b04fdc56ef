# A box resting on a floor: four contact points, for the --stats test.
guidesim: 1
duration: 0.5
bodies:
  - name: floor
    type: static
    shape: {plane: {normal: [0, 1, 0], offset: 0}}
  - name: box
    shape: {box: {size: [0.5, 0.5, 0.5]}}
    position: [0, 0.25, 0]
