# Offscreen renderer: OSMesa (llvmpipe), OpenGL 3.3 core. Link only OSMesa (never libGL or
# OpenGL::GL next to it: that breaks GL silently, deps-probe.md).
add_library(guidesim_render renderer.cpp camera.cpp overlay.cpp overlay_builder.cpp
  tessellate.cpp)
target_link_libraries(guidesim_render
  PUBLIC guidesim_scene guidesim_snapshot guidesim_deform
  PRIVATE PkgConfig::OSMESA Threads::Threads guidesim_warnings)
# Text labels (render --compare's panel titles): FreeType, inside label.cpp only.
find_package(Freetype REQUIRED)
add_library(guidesim_label label.cpp)
target_link_libraries(guidesim_label PUBLIC guidesim_core PRIVATE Freetype::Freetype guidesim_warnings)
