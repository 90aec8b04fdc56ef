guidesim_test(deform_field_test SOURCES field_test.cpp LIBS guidesim_deform)
