# The shot pipeline (shot.h): simulation or cache -> snapshots -> renderer -> frames, video,
# manifest; and simulate's CSV and cache. What the commands drive.
add_library(guidesim_shot identity.cpp shot.cpp shot_folder.cpp frame_source.cpp manifest.cpp compare.cpp merge.cpp)
target_link_libraries(guidesim_shot
  PUBLIC guidesim_render guidesim_sim guidesim_cache guidesim_io
  PRIVATE guidesim_label
  PRIVATE nlohmann_json::nlohmann_json guidesim_warnings)
