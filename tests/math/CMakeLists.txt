guidesim_test(math_test SOURCES spline_test.cpp LIBS guidesim_math)
