# A scene error on line 7 (a negative radius): report exits 2 and writes nothing.
guidesim: 1
name: bad_report
duration: 0.5
bodies:
  - name: ball
    shape: {sphere: {radius: -1}}
