# The shot report (report.h): figures of the guidance from a shot's frame snapshots, written
# as a self-contained report.html (inline SVG plots) and report.md. Pure: no render, no GL.
add_library(guidesim_report report.cpp html.cpp markdown.cpp svg.cpp text.cpp)
target_link_libraries(guidesim_report PUBLIC guidesim_scene guidesim_snapshot guidesim_math
  PRIVATE guidesim_control
  PRIVATE guidesim_warnings)
