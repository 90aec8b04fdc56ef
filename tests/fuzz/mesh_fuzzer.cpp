// libFuzzer target: bytes -> the mesh importer (ReadMeshFile, assimp) for each format, then
// the topology check and the convex hull of the result, as a scene's mesh shape does.
// The first byte picks the format (its value modulo the number of formats, see kFormats);
// the rest is written to a temporary file with that extension, since assimp picks its
// importer by extension. Built with -DGUIDESIM_FUZZ=ON (clang); run by scripts/fuzz.sh.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "io/mesh.h"
#include "io/mesh_isolation.h"

namespace {

// Keep in step with tests/fuzz/make-corpus.sh (which prefixes each seed with its index).
constexpr const char* kFormats[] = {"obj", "stl", "ply", "gltf", "glb", "off"};
constexpr size_t kFormatCount = sizeof(kFormats) / sizeof(kFormats[0]);

const std::string& WorkDir() {
  static const std::string dir = [] {
    const char* tmp = std::getenv("TMPDIR");
    std::string templ = std::string(tmp != nullptr && *tmp != '\0' ? tmp : "/tmp") +
                        "/guidesim-fuzz-mesh-XXXXXX";
    if (mkdtemp(templ.data()) == nullptr) {
      std::perror("mesh_fuzzer: mkdtemp");
      std::abort();
    }
    return templ;
  }();
  return dir;
}

// Removes the work folder at exit (it holds a copy of the name: static destruction order).
struct RemoveAtExit {
  std::string dir;
  ~RemoveAtExit() {
    for (const char* ext : kFormats) std::remove((dir + "/mesh." + ext).c_str());
    rmdir(dir.c_str());
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static RemoveAtExit cleanup{WorkDir()};
  if (size == 0) return 0;
  const std::string path = WorkDir() + "/mesh." + kFormats[data[0] % kFormatCount];
  FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) {
    std::perror("mesh_fuzzer: fopen");
    std::abort();
  }
  if (size > 1 && std::fwrite(data + 1, 1, size - 1, f) != size - 1) std::abort();
  std::fclose(f);

  guidesim::TriMesh mesh;
  // Through the child process, as the scene loader reads meshes: an abort inside assimp (which
  // we cannot fix; one in its post-processing is still open) is an error about the file.
  // A 5 s budget, under libFuzzer's -timeout=10: an assimp hang is an error too.
  guidesim::MeshIsolation limits;
  limits.seconds = 5;
  const std::string error =
      guidesim::ReadMeshFileIsolated(path, guidesim::Vec3(1, 1, 1), &mesh, limits).message();
  std::remove(path.c_str());
  if (!error.empty()) return 0;
  // ReadMeshFile promises triangles over its own vertices.
  if (mesh.triangles.empty()) __builtin_trap();
  for (const auto& t : mesh.triangles) {
    for (int i : t) {
      if (i < 0 || static_cast<size_t>(i) >= mesh.vertices.size()) __builtin_trap();
    }
  }
  (void)guidesim::CheckTopology(mesh);
  (void)guidesim::SignedVolume(mesh);
  guidesim::TriMesh hull;
  (void)guidesim::ConvexHull(mesh.vertices, &hull);
  return 0;
}
