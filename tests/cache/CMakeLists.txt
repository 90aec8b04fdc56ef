guidesim_test(cache_codec_test SOURCES codec_test.cpp LIBS guidesim_cache)
guidesim_test(cache_test SOURCES cache_test.cpp LIBS guidesim_cache)
guidesim_test(cache_robustness_test SOURCES robustness_test.cpp LIBS guidesim_cache)

# The cache reader's libFuzzer target (the top-level CMakeLists.txt instruments every
# library with GUIDESIM_FUZZ=ON): build-fuzz/tests/cache/fuzz_cache CORPUS_DIR.
if(GUIDESIM_FUZZ)
  add_executable(fuzz_cache fuzz_cache.cpp)
  target_link_libraries(fuzz_cache PRIVATE guidesim_cache guidesim_warnings)
  target_compile_options(fuzz_cache PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_cache PRIVATE -fsanitize=fuzzer)
endif()
