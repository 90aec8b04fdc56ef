guidesim_test(app_cli_test SOURCES cli_test.cpp LIBS guidesim_io)
add_dependencies(app_cli_test guidesim)
guidesim_test(app_diff_test SOURCES diff_test.cpp LIBS guidesim_io nlohmann_json::nlohmann_json)
add_dependencies(app_diff_test guidesim)
