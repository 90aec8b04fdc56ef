// libFuzzer target (-DGUIDESIM_FUZZ=ON, clang): bytes -> a cache file -> CacheReader::Inspect,
// every frame read back, the last checkpoint. Any crash, sanitizer report or allocation past
// libFuzzer's -rss_limit_mb is a finding.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>

#include "cache/cache.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // In TMPDIR (scripts/fuzz.sh points it into the build folder).
  static const std::string path =
      (std::filesystem::temp_directory_path() / ("guidesim_fuzz_cache_" + std::to_string(::getpid()) + ".gsc")).string();
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return 0;
  std::fwrite(data, 1, size, f);
  std::fclose(f);
  guidesim::CacheReader r;
  if (guidesim::CacheReader::Inspect(path, &r).ok()) {
    for (std::int64_t i = 0; i < r.frames(); ++i) {
      guidesim::FrameSnapshot s;
      (void)r.ReadFrame(i, &s);
    }
    std::optional<guidesim::CacheCheckpoint> cp;
    (void)r.CheckpointAtOrBefore(r.frames(), &cp);
    (void)r.note();
  }
  return 0;
}
