add_library(guidesim_math types.cpp spline.cpp path_frame.cpp)
target_link_libraries(guidesim_math PUBLIC guidesim_core Eigen3::Eigen PRIVATE guidesim_warnings)
