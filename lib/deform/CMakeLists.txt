# The implicit deformable model: cores, depth field, contact quadrature, display surface.
add_library(guidesim_deform field.cpp flesh.cpp contact.cpp display.cpp)
target_link_libraries(guidesim_deform PUBLIC guidesim_collision guidesim_scene PRIVATE guidesim_warnings)
