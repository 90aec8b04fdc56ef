add_library(guidesim_sim advice.cpp flesh_contacts.cpp impact.cpp mass.cpp mesh_mass.cpp compiled_model.cpp world.cpp sync.cpp scripts.cpp frames.cpp state_io.cpp telemetry.cpp contact_solver.cpp joint_solver.cpp)
target_link_libraries(guidesim_sim PUBLIC guidesim_deform guidesim_collision guidesim_control guidesim_scene guidesim_snapshot PRIVATE guidesim_warnings)
