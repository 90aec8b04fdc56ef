add_library(guidesim_io png.cpp)
target_link_libraries(guidesim_io PUBLIC guidesim_math PRIVATE PNG::PNG guidesim_warnings)
