guidesim_test(scene_loader_test SOURCES loader_test.cpp LIBS guidesim_scene)
