guidesim_test(render_test SOURCES render_test.cpp LIBS guidesim_render guidesim_io)
guidesim_test(render_mesh_test SOURCES mesh_render_test.cpp LIBS guidesim_render guidesim_io)

# Writes preview PNGs of the test scenes (render_preview OUT_DIR); not registered as a test.
add_executable(render_preview preview.cpp)
target_link_libraries(render_preview PRIVATE guidesim_render guidesim_io guidesim_warnings)
guidesim_test(render_overlay_test SOURCES overlay_test.cpp LIBS guidesim_render guidesim_io)
guidesim_test(render_frame_mesh_test SOURCES frame_mesh_test.cpp LIBS guidesim_render)
guidesim_test(render_overlay_builder_test SOURCES overlay_builder_test.cpp LIBS guidesim_render)
guidesim_test(render_overlay_builder_sim_test SOURCES overlay_builder_sim_test.cpp
  LIBS guidesim_render guidesim_sim)
guidesim_test(render_follow_camera_test SOURCES follow_camera_test.cpp LIBS guidesim_render guidesim_sim guidesim_io)
