add_library(guidesim_sim mass.cpp mesh_mass.cpp world.cpp frames.cpp telemetry.cpp contact_solver.cpp joint_solver.cpp)
target_link_libraries(guidesim_sim PUBLIC guidesim_collision guidesim_control guidesim_scene PRIVATE guidesim_warnings)
