# One benchmark executable per source file (Google Benchmark). Run in Release.
add_executable(bench_render bench_render.cpp)
target_include_directories(bench_render PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(bench_render PRIVATE benchmark::benchmark guidesim_render guidesim_warnings)

add_executable(bench_png bench_png.cpp)
target_compile_definitions(bench_png PRIVATE GUIDESIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(bench_png PRIVATE benchmark::benchmark guidesim_render guidesim_sim guidesim_io
  guidesim_warnings)

add_executable(bench_collision bench_collision.cpp)
# fcl too: the benchmark compares against FCL's broadphase and box-box.
target_link_libraries(bench_collision PRIVATE benchmark::benchmark guidesim_collision fcl
  guidesim_warnings)

add_executable(bench_guidance bench_guidance.cpp)
target_link_libraries(bench_guidance PRIVATE benchmark::benchmark guidesim_control guidesim_warnings)

add_executable(bench_joints bench_joints.cpp)
target_link_libraries(bench_joints PRIVATE benchmark::benchmark guidesim_sim guidesim_warnings)

add_executable(bench_pipeline bench_pipeline.cpp)
target_compile_definitions(bench_pipeline PRIVATE GUIDESIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(bench_pipeline PRIVATE benchmark::benchmark guidesim_render guidesim_sim
  guidesim_io guidesim_warnings)
target_include_directories(bench_joints PRIVATE ${PROJECT_SOURCE_DIR}/tests)

add_executable(bench_deform bench_deform.cpp)
target_link_libraries(bench_deform PRIVATE benchmark::benchmark guidesim_deform guidesim_warnings)
target_include_directories(bench_deform PRIVATE ${PROJECT_SOURCE_DIR}/tests)

add_executable(bench_shots bench_shots.cpp)
target_compile_definitions(bench_shots PRIVATE GUIDESIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(bench_shots PRIVATE benchmark::benchmark guidesim_render guidesim_sim
  guidesim_scene guidesim_warnings)

add_executable(bench_sync bench_sync.cpp)
target_link_libraries(bench_sync PRIVATE benchmark::benchmark guidesim_sim guidesim_warnings)
target_include_directories(bench_sync PRIVATE ${PROJECT_SOURCE_DIR}/tests)

add_executable(bench_outputs bench_outputs.cpp)
target_link_libraries(bench_outputs PRIVATE benchmark::benchmark guidesim_shot guidesim_warnings)
