// Mesh files read in a child process (io/mesh_isolation.h): the files the mesh fuzzer found
// that make assimp itself abort, loop or allocate gigabytes give an error about the file, in
// bounded time, and a good file reads exactly as it does in this process.
#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <stdexcept>
#include <string>

#include "io/mesh.h"
#include "io/mesh_isolation.h"

namespace guidesim {
namespace {

const std::string kHostile = std::string(GUIDESIM_SOURCE_DIR) + "/tests/io/data/hostile/";
const std::string kAssets = std::string(GUIDESIM_SOURCE_DIR) + "/assets/";

struct Outcome {
  std::string error;
  double seconds = 0;
};

Outcome Read(const std::string& path, const MeshIsolation& limits) {
  const auto t0 = std::chrono::steady_clock::now();
  TriMesh mesh;
  Outcome o;
  o.error = ReadMeshFileIsolated(path, Vec3(1, 1, 1), &mesh, limits).message();
  o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!o.error.empty()) {
    EXPECT_TRUE(mesh.triangles.empty());
    EXPECT_TRUE(mesh.vertices.empty());
  }
  return o;
}

TEST(mesh_isolation, GoodFilesReadAsInProcess) {
  for (const char* name : {"torus.ply", "cube.obj", "sphere.stl", "cone.glb", "bird_body.obj"}) {
    TriMesh direct, isolated;
    ASSERT_EQ(ReadMeshFile(kAssets + name, Vec3(1, 2, 3), &direct).message(), "") << name;
    ASSERT_EQ(ReadMeshFileIsolated(kAssets + name, Vec3(1, 2, 3), &isolated).message(), "") << name;
    ASSERT_EQ(direct.vertices.size(), isolated.vertices.size()) << name;
    ASSERT_EQ(direct.triangles, isolated.triangles) << name;
    for (size_t i = 0; i < direct.vertices.size(); ++i) {
      ASSERT_EQ(direct.vertices[i], isolated.vertices[i]) << name;  // bit for bit
    }
  }
}

TEST(mesh_isolation, ErrorsOfTheReaderComeThroughUnchanged) {
  TriMesh direct, isolated;
  const std::string path = kAssets + "README.md";
  const std::string e = ReadMeshFile(path, Vec3(1, 1, 1), &direct).message();
  ASSERT_NE(e, "");
  EXPECT_EQ(ReadMeshFileIsolated(path, Vec3(1, 1, 1), &isolated).message(), e);
}

// Every file the fuzzer saved: an error or a mesh, never a crash or a hang of this process.
// The budget here is short (5 s) so that a hang shows as the time-out message.
TEST(mesh_isolation, FuzzerFindingsNeverTakeTheProcess) {
  MeshIsolation limits;
  limits.seconds = 5;
  limits.memory_bytes = std::size_t{2} << 30;
  for (const char* name :
       {"abort-ply-triangulate-assert.ply", "timeout-ply-header-without-end_header.ply",
        "timeout-ply-bad-element-line-seek-loop.ply", "oom-glb-4gb-chunk-length.glb",
        "leak-ply-vertex-list-cut-short.ply", "leak-ascii-stl-unterminated-facet.stl"}) {
    const Outcome o = Read(kHostile + name, limits);
    std::printf("%s: %.2f s: %s\n", name, o.seconds, o.error.c_str());
    EXPECT_LT(o.seconds, limits.seconds + 2) << name;
  }
  // The forged glb chunk length (4 GB in a 1.6 KB file) is refused before assimp allocates.
  EXPECT_EQ(Read(kHostile + "oom-glb-4gb-chunk-length.glb", limits).error,
            "has a binary glTF chunk of 4143973052 bytes that runs past the end of the file "
            "(1628 bytes)");
}

// Each way a reader can fail inside the child, made on purpose.
std::string Isolated(const std::function<Status(TriMesh*)>& read, double seconds = 5) {
  MeshIsolation limits;
  limits.seconds = seconds;
  limits.memory_bytes = std::size_t{1} << 30;
  TriMesh mesh;
  const std::string e = RunMeshReaderIsolated(read, &mesh, limits).message();
  if (!e.empty()) {
    EXPECT_TRUE(mesh.triangles.empty());
  }
  return e;
}

TEST(mesh_isolation, HangIsCutAtTheBudget) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::string e = Isolated([](TriMesh*) {
    for (;;) pause();
    return OkStatus();
  }, 0.5);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(e, "cannot be read: the mesh reader (assimp) did not finish within 0.5 s, the limit "
               "for one file");
  EXPECT_LT(s, 1.5);
}

TEST(mesh_isolation, CrashIsAnError) {
  EXPECT_EQ(Isolated([](TriMesh*) -> Status { std::abort(); }),
            "cannot be read: the mesh reader (assimp) crashed on this file (signal 6, SIGABRT); "
            "it is damaged or not a mesh of its format");
}

TEST(mesh_isolation, ExceptionIsAnError) {
  EXPECT_EQ(Isolated([](TriMesh*) -> Status { throw std::runtime_error("bad bytes"); }),
            "cannot be read (bad bytes)");
}

#if !defined(__SANITIZE_ADDRESS__) && !(defined(__has_feature) && __has_feature(address_sanitizer))
TEST(mesh_isolation, MemoryPastTheBudgetIsAnError) {
  EXPECT_EQ(Isolated([](TriMesh* m) {
              m->vertices.resize(std::size_t{1} << 28);  // 6 GB of vertices, 1 GB allowed
              return OkStatus();
            }),
            "cannot be read: the mesh reader needs more than the limit of 1.07 GB of memory for "
            "it");
}
#endif

TEST(mesh_isolation, ABigMeshComesBackWhole) {
  TriMesh made;
  for (int i = 0; i < 300000; ++i) made.vertices.emplace_back(i, -i, 0.5 * i);
  for (int i = 0; i + 2 < 300000; ++i) made.triangles.push_back({i, i + 1, i + 2});
  MeshIsolation limits;
  TriMesh got;
  ASSERT_EQ(RunMeshReaderIsolated(
                [&](TriMesh* m) {
                  *m = made;
                  return OkStatus();
                },
                &got, limits)
                .message(),
            "");
  EXPECT_EQ(got.vertices, made.vertices);
  EXPECT_EQ(got.triangles, made.triangles);
}

}  // namespace
}  // namespace guidesim
