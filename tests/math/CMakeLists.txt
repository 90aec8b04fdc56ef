guidesim_test(math_test SOURCES spline_test.cpp LIBS guidesim_math)
guidesim_test(math_path_frame_test SOURCES path_frame_test.cpp LIBS guidesim_math)
