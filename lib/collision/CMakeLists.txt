# FCL is included by fcl_bridge.cpp only (its templates are heavy to compile).
add_library(guidesim_collision collision.cpp broadphase.cpp mesh_bvh.cpp pair_dispatch.cpp
            narrowphase.cpp fcl_bridge.cpp)
target_link_libraries(guidesim_collision PUBLIC guidesim_scene PRIVATE fcl guidesim_warnings)
