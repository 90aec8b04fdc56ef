add_library(guidesim_scene model.cpp loader.cpp yaml_reader.cpp)
target_link_libraries(guidesim_scene PUBLIC guidesim_math PRIVATE guidesim_io yaml-cpp guidesim_warnings)
