guidesim_test(cache_codec_test SOURCES codec_test.cpp LIBS guidesim_cache)
guidesim_test(cache_test SOURCES cache_test.cpp LIBS guidesim_cache)
guidesim_test(cache_robustness_test SOURCES robustness_test.cpp LIBS guidesim_cache)

