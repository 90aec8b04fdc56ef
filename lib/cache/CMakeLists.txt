# The simulation cache (docs/cache-format.md): an append-only file of checksummed records,
# FrameSnapshots and State checkpoints. zlib (its crc32) stays inside; it is already linked
# through libpng.
find_package(ZLIB REQUIRED)
add_library(guidesim_cache cache.cpp snapshot_codec.cpp crc32.cpp)
target_link_libraries(guidesim_cache PUBLIC guidesim_snapshot guidesim_core
  PRIVATE ZLIB::ZLIB guidesim_warnings)
