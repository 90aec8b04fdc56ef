add_library(guidesim_sim mass.cpp world.cpp frames.cpp telemetry.cpp)
target_link_libraries(guidesim_sim PUBLIC guidesim_scene PRIVATE guidesim_warnings)
