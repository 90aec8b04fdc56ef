# The implicit deformable model (issue 11, in progress): its field, cores and closed forms.
add_library(guidesim_deform field.cpp)
target_link_libraries(guidesim_deform PUBLIC guidesim_scene PRIVATE guidesim_warnings)
