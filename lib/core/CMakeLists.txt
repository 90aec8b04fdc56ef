add_library(guidesim_core diagnostics.cpp atomic_file.cpp regular_file.cpp progress.cpp profile.cpp)
target_include_directories(guidesim_core PUBLIC ${PROJECT_SOURCE_DIR}/lib ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(guidesim_core PRIVATE guidesim_warnings)
