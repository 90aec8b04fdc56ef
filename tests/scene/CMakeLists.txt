guidesim_test(scene_loader_test SOURCES loader_test.cpp LIBS guidesim_scene)
guidesim_test(scene_mesh_test SOURCES mesh_scene_test.cpp LIBS guidesim_scene)
