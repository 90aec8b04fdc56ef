# glTF 2.0 export of a shot (gltf.h, docs/export.md) with tinygltf (Debian libtinygltf-dev,
# its shared library): tinygltf stays private to this module.
find_package(TinyGLTF REQUIRED)
add_library(guidesim_gltf gltf.cpp)
target_link_libraries(guidesim_gltf
  PUBLIC guidesim_scene guidesim_snapshot guidesim_core
  PRIVATE guidesim_render guidesim_deform TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json
    guidesim_warnings)
