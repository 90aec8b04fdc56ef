# libFuzzer targets (-DGUIDESIM_FUZZ=ON, clang only; the top-level CMakeLists.txt builds every
# library of this folder with ASan, UBSan and coverage instrumentation). scripts/fuzz.sh builds
# them, prepares the seed corpus (make-corpus.sh) and runs them.
#   fuzz_scene  bytes -> LoadSceneFromString  (dictionary scene.dict)
#   fuzz_mesh   first byte: format, rest -> ReadMeshFile, CheckTopology, ConvexHull (mesh.dict)
#   fuzz_cache  bytes -> a cache file -> CacheReader, every frame, the last checkpoint (cache.dict)
function(guidesim_fuzzer name)
  cmake_parse_arguments(F "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${F_SOURCES})
  target_link_libraries(${name} PRIVATE ${F_LIBS} guidesim_warnings)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${name} PRIVATE GUIDESIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()

guidesim_fuzzer(fuzz_scene SOURCES scene_fuzzer.cpp LIBS guidesim_scene)
guidesim_fuzzer(fuzz_mesh SOURCES mesh_fuzzer.cpp LIBS guidesim_io)
guidesim_fuzzer(fuzz_cache SOURCES cache_fuzzer.cpp LIBS guidesim_cache)
