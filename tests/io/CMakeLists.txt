guidesim_test(io_png_test SOURCES png_test.cpp LIBS guidesim_io)
