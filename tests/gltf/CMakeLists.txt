# glTF export (lib/gltf, guidesim export; docs/export.md): the mapping, read back with
# tinygltf's loader, and the shipped scenes checked by real clients.
find_package(TinyGLTF REQUIRED)
guidesim_test(gltf_test SOURCES gltf_test.cpp
  LIBS guidesim_gltf guidesim_sim guidesim_deform guidesim_scene TinyGLTF::TinyGLTF)
# The CLI tests run the guidesim binary.
add_dependencies(gltf_test guidesim)

# Every shipped scene, exported as .glb and .gltf, through the Khronos glTF validator
# (validate.mjs: 0 errors and 0 warnings), the whole shot.
file(GLOB GUIDESIM_GLTF_SCENES RELATIVE ${PROJECT_SOURCE_DIR}
  ${PROJECT_SOURCE_DIR}/scenes/*.yaml ${PROJECT_SOURCE_DIR}/scenes/bird/*.yaml
  ${PROJECT_SOURCE_DIR}/scenes/examples/*.yaml ${PROJECT_SOURCE_DIR}/scenes/sync/*.yaml)
list(SORT GUIDESIM_GLTF_SCENES)
foreach(scene IN LISTS GUIDESIM_GLTF_SCENES)
  string(REGEX REPLACE "^scenes/|\\.yaml$" "" name "${scene}")
  string(REPLACE "/" "_" name "${name}")
  add_test(NAME gltf_validator_${name}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/export_check.sh validate
      ${PROJECT_BINARY_DIR}/app/guidesim ${scene} ${PROJECT_BINARY_DIR}/gltf-checks/validator
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(gltf_validator_${name} PROPERTIES TIMEOUT 300 LABELS "gltf;client")
endforeach()

# (Label "client": the tests of what a real client reads. scripts/test.sh runs them in its
# Release stage; the sanitized stage leaves them out, as they test the file, not our memory.)

# Blender 3.4 imports the .glb headless and reads every body's world pose back at 7 frames
# on telemetry rows (blender_check.py: 1e-4 m, 0.01 degrees; fps and frame range). Three
# scenes always (the bird with balls, the knockdown, Simply Implicit: about 35 s in all);
# every shipped scene with GUIDESIM_BLENDER_FULL=ON (scripts/test.sh; about 2 min more).
option(GUIDESIM_BLENDER_FULL "Run the Blender read-back on every shipped scene" OFF)
set(GUIDESIM_BLENDER_SCENES scenes/bird/balls.yaml scenes/knockdown.yaml
  scenes/simply_implicit.yaml)
if(GUIDESIM_BLENDER_FULL)
  set(GUIDESIM_BLENDER_SCENES ${GUIDESIM_GLTF_SCENES})
endif()
foreach(scene IN LISTS GUIDESIM_BLENDER_SCENES)
  string(REGEX REPLACE "^scenes/|\\.yaml$" "" name "${scene}")
  string(REPLACE "/" "_" name "${name}")
  add_test(NAME gltf_blender_${name}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/export_check.sh blender
      ${PROJECT_BINARY_DIR}/app/guidesim ${scene} ${PROJECT_BINARY_DIR}/gltf-checks/blender
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(gltf_blender_${name} PROPERTIES TIMEOUT 600 LABELS "gltf;client")
endforeach()
