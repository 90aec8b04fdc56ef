// libFuzzer target: bytes -> the scene reader (LoadSceneFromString), as `guidesim check` runs
// it. Mesh files resolve against the shipped scenes/ folder, so `../assets/cube.obj` and the
// other shipped meshes load. Built with -DGUIDESIM_FUZZ=ON (clang); run by scripts/fuzz.sh.
#include <cstddef>
#include <cstdint>
#include <string>

#include "scene/loader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string base_dir = std::string(GUIDESIM_SOURCE_DIR) + "/scenes";
  const std::string text(reinterpret_cast<const char*>(data), size);
  const guidesim::LoadResult result =
      guidesim::LoadSceneFromString(text, "fuzz.yaml", base_dir);
  // Exactly one of the two: a model, or at least one error (never silence, never both).
  if (result.model.has_value() == result.diagnostics.HasErrors()) __builtin_trap();
  if (result.diagnostics.HasErrors() && result.diagnostics.Format().empty()) __builtin_trap();
  return 0;
}
