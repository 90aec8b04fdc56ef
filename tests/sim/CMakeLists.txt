guidesim_test(sim_mass_test SOURCES mass_test.cpp LIBS guidesim_sim)
guidesim_test(sim_world_test SOURCES world_test.cpp LIBS guidesim_sim)
