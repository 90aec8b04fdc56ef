guidesim_test(core_test SOURCES diagnostics_test.cpp LIBS guidesim_core)
