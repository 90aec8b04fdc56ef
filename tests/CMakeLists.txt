# guidesim_test(NAME SOURCES... LIBS ...): one GoogleTest executable registered with CTest.
function(guidesim_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main guidesim_warnings)
  target_compile_definitions(${name} PRIVATE
    GUIDESIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    GUIDESIM_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(core)
add_subdirectory(math)
add_subdirectory(control)
add_subdirectory(scene)
add_subdirectory(collision)
add_subdirectory(sim)
add_subdirectory(render)
add_subdirectory(io)
add_subdirectory(app)
