# guidesim_test(NAME SOURCES... LIBS ... [LABELS ...]): one GoogleTest executable registered
# with CTest (label "client": a real client's check, run by scripts/test.sh's Release stage).
function(guidesim_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main guidesim_warnings)
  # Shared test helpers live under tests/ (sim/builders.h, sim/run.h, render/scenes.h, ...).
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  # A test's own code is setting up and checking; what it tests is in lib/, built at the
  # build's level. -O1 compiles a test file in 0.65-0.8 of -O3's time (GCC 12: 7.2 -> 4.8 s,
  # 7.6 -> 4.9 s, 4.8 -> 3.9 s for three of them) and the suite runs as fast.
  target_compile_options(${name} PRIVATE -O1)
  # GUIDESIM_SANITIZED: 1 in a sanitizer build (tests/sanitized.h).
  if(GUIDESIM_SANITIZE)
    set(sanitized 1)
  else()
    set(sanitized 0)
  endif()
  target_compile_definitions(${name} PRIVATE
    GUIDESIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    GUIDESIM_BINARY_DIR="${PROJECT_BINARY_DIR}"
    GUIDESIM_SANITIZED=${sanitized})
  if(T_LABELS)
    gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60
      PROPERTIES LABELS "${T_LABELS}")
  else()
    gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

add_subdirectory(core)
add_subdirectory(math)
add_subdirectory(control)
add_subdirectory(scene)
add_subdirectory(collision)
add_subdirectory(sim)
add_subdirectory(deform)
add_subdirectory(cache)
add_subdirectory(render)
add_subdirectory(shot)
add_subdirectory(gltf)
add_subdirectory(io)
add_subdirectory(app)
add_subdirectory(report)
add_subdirectory(farm)
add_subdirectory(security)

# The image regression set (scripts/regress.sh): shipped scenes against tests/golden/scenes.
add_test(NAME regress COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/regress.sh
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
# Under the sanitizers only each scene's last frame: every scene simulated once, whole (the
# three frames simulated each scene 1.5 times over, 137 s there).
if(GUIDESIM_SANITIZE)
  set(regress_frames last)
else()
  set(regress_frames all)
endif()
set_tests_properties(regress PROPERTIES
  ENVIRONMENT
  "GUIDESIM=${PROJECT_BINARY_DIR}/app/guidesim;OUT=${PROJECT_BINARY_DIR}/regress;REGRESS_FRAMES=${regress_frames}"
  TIMEOUT 600)

# scripts/render-all.sh: renders the scenes it is given in parallel, fails if one fails.
# (Each test its own -o: the two render small.yaml, and a folder takes one render at a time.)
add_test(NAME render_all_renders_scenes COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/render-all.sh -j 2
  -o ${PROJECT_BINARY_DIR}/render-all/ok
  tests/app/data/small.yaml tests/app/data/rest.yaml -- --width 32 --height 32 --samples 1
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
add_test(NAME render_all_fails_on_a_bad_scene COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/render-all.sh
  -o ${PROJECT_BINARY_DIR}/render-all/bad
  tests/app/data/small.yaml tests/app/data/bad.yaml -- --width 32 --height 32 --samples 1
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(render_all_fails_on_a_bad_scene PROPERTIES WILL_FAIL TRUE)
set_tests_properties(render_all_renders_scenes render_all_fails_on_a_bad_scene PROPERTIES
  ENVIRONMENT "GUIDESIM=${PROJECT_BINARY_DIR}/app/guidesim")
# ... run from elsewhere, with guidesim on PATH: relative paths, nothing written outside -o.
add_test(NAME render_all_writes_only_under_its_root COMMAND bash
  ${PROJECT_SOURCE_DIR}/tests/app/render_all_test.sh ${PROJECT_SOURCE_DIR}
  ${PROJECT_BINARY_DIR}/app/guidesim)
set_tests_properties(render_all_writes_only_under_its_root PROPERTIES TIMEOUT 300)
