#pragma once
// Reading a mesh file in a child process. assimp (the system's library, which we cannot fix)
// has bugs that no check of ours can rule out on every input: importers that loop forever,
// abort on an internal assertion, or allocate gigabytes on a few forged bytes (found by the
// mesh fuzzer, tests/fuzz/). Run in a child with a time and memory budget, any of them becomes
// an error message about the file, and the scene reader goes on.
#include <cstddef>
#include <functional>
#include <string>

#include "core/status.h"
#include "math/trimesh.h"
#include "math/types.h"

namespace guidesim {

struct MeshIsolation {
  double seconds = 0;   // wall-clock budget of one file (unit: s); 0: 60 s + 1 s per MiB of it
  std::size_t memory_bytes = std::size_t{8} << 30;  // address space of the child (bytes)
  bool isolate = true;                        // false: read in this process (no protection)
};

// Reads the mesh file `path` exactly as ReadMeshFile does (same result, same messages), in a
// forked child process limited by `limits`. Also returns an error when the child
// crashes ("the mesh reader crashed on this file (signal 6, SIGABRT)"), runs out of its memory
// or time budget, or cannot be started. Call it before starting threads: a forked child of a
// threaded process may deadlock in malloc.
Status ReadMeshFileIsolated(const std::string& path, const Vec3& scale, TriMesh* out,
                            const MeshIsolation& limits = {});

// The runner behind both: `read` (a mesh reader) in a child process under `limits`; its
// Status and mesh come back through a pipe. Exposed for the tests.
Status RunMeshReaderIsolated(const std::function<Status(TriMesh*)>& read, TriMesh* out,
                             const MeshIsolation& limits);

// Same for bytes in memory (ReadMeshFromMemory).
Status ReadMeshFromMemoryIsolated(const std::string& bytes, const std::string& extension,
                                  const Vec3& scale, TriMesh* out,
                                  const MeshIsolation& limits = {});

}  // namespace guidesim
