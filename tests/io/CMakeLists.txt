guidesim_test(io_png_test SOURCES png_test.cpp LIBS guidesim_io)
guidesim_test(io_mesh_test SOURCES mesh_test.cpp LIBS guidesim_io)
guidesim_test(io_image_diff_test SOURCES image_diff_test.cpp LIBS guidesim_io)
