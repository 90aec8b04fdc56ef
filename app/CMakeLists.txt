add_library(guidesim_app commands.cpp common.cpp diff.cpp export.cpp merge.cpp report.cpp)
target_include_directories(guidesim_app PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(guidesim_app PUBLIC guidesim_shot guidesim_render guidesim_sim guidesim_io
  guidesim_gltf guidesim_report
  PRIVATE nlohmann_json::nlohmann_json guidesim_warnings)

add_executable(guidesim main.cpp option_checks.cpp)
target_link_libraries(guidesim PRIVATE guidesim_app CLI11::CLI11 guidesim_warnings)
