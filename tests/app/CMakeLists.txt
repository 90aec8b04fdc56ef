guidesim_test(app_cli_test SOURCES cli_test.cpp LIBS guidesim_io)
add_dependencies(app_cli_test guidesim)
