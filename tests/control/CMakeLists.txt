guidesim_test(control_test SOURCES target_test.cpp LIBS guidesim_control)
