// Mesh files are looked for in the scene's folder, then in each asset folder in order
// (LoadOptions::asset_dirs: --assets, then GUIDESIM_ASSETS); absolute paths as they are. A
// missing file's error lists every place looked in, in order. Suite `asset_path`.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "scene/loader.h"
#include "temp_dir.h"

namespace guidesim {
namespace {

namespace fs = std::filesystem;

const std::string kCube = std::string(GUIDESIM_SOURCE_DIR) + "/assets/cube.obj";

class AssetPath : public test::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    for (const char* d : {"scene", "a1", "a2"}) fs::create_directories(dir_ / d);
  }
  // A scene in root/scene whose one body uses `file` (line 5, the `mesh` key at column 13,
  // the file value at column 26).
  LoadResult Load(const std::string& file, const std::vector<std::string>& dirs) {
    const fs::path scene = dir_ / "scene" / "s.yaml";
    std::ofstream(scene) << "guidesim: 1\nduration: 1\nbodies:\n  - name: thing\n"
                            "    shape: {mesh: {file: " + file + ", scale: [1, 1, 1]}}\n";
    LoadOptions options;
    options.asset_dirs = dirs;
    return LoadScene(scene.string(), options);
  }
  // Writes a cube scaled by `k` (so the copies can be told apart) at `path`.
  void Cube(const fs::path& path, double k) {
    std::ifstream in(kCube);
    std::ofstream out(path);
    std::string line;
    while (std::getline(in, line)) {
      if (line.rfind("v ", 0) == 0) {
        double x, y, z;
        std::sscanf(line.c_str(), "v %lf %lf %lf", &x, &y, &z);
        out << "v " << k * x << " " << k * y << " " << k * z << "\n";
      } else {
        out << line << "\n";
      }
    }
  }
  double Size(const LoadResult& r) {
    const TriMesh& m = *r.model->bodies[0].shape.mesh.triangles;
    double hi = 0;
    for (const Vec3& v : m.vertices) hi = std::max(hi, v.x());
    return 2 * hi;
  }
  std::string Dir(const char* d) { return (dir_ / d).string(); }
};

TEST_F(AssetPath, FoundInAnAssetFolder) {
  Cube(dir_ / "a2" / "box.obj", 2);
  const LoadResult r = Load("box.obj", {Dir("a1"), Dir("a2")});
  ASSERT_TRUE(r.model) << r.diagnostics.Format();
  EXPECT_EQ(r.model->bodies[0].shape.mesh.file, (dir_ / "a2" / "box.obj").string());
  EXPECT_DOUBLE_EQ(Size(r), 2);
}

TEST_F(AssetPath, SceneFolderFirstThenAssetFoldersInOrder) {
  Cube(dir_ / "a1" / "box.obj", 3);
  Cube(dir_ / "a2" / "box.obj", 2);
  LoadResult r = Load("box.obj", {Dir("a1"), Dir("a2")});
  ASSERT_TRUE(r.model) << r.diagnostics.Format();
  EXPECT_DOUBLE_EQ(Size(r), 3);
  r = Load("box.obj", {Dir("a2"), Dir("a1")});
  ASSERT_TRUE(r.model) << r.diagnostics.Format();
  EXPECT_DOUBLE_EQ(Size(r), 2);
  Cube(dir_ / "scene" / "box.obj", 5);
  r = Load("box.obj", {Dir("a1"), Dir("a2")});
  ASSERT_TRUE(r.model) << r.diagnostics.Format();
  EXPECT_DOUBLE_EQ(Size(r), 5);
}

TEST_F(AssetPath, MissingFileListsEveryPlaceInOrder) {
  const LoadResult r = Load("sub/box.obj", {Dir("a2"), Dir("a1")});
  EXPECT_FALSE(r.model);
  ASSERT_EQ(r.diagnostics.Total(), 1) << r.diagnostics.Format();
  const Diagnostic& d = r.diagnostics.Items()[0];
  EXPECT_EQ(d.loc.line, 5);
  EXPECT_EQ(d.loc.col, 26);
  EXPECT_EQ(d.message, "body 'thing': shape.mesh.file names a file that does not exist: "
                       "'sub/box.obj' (looked for " + (dir_ / "scene/sub/box.obj").string() +
                           ", " + (dir_ / "a2/sub/box.obj").string() + ", " +
                           (dir_ / "a1/sub/box.obj").string() + ")");
}

TEST_F(AssetPath, AbsolutePathIsUsedAsItIs) {
  Cube(dir_ / "a1" / "box.obj", 2);
  const std::string abs = (dir_ / "a2" / "box.obj").string();
  const LoadResult r = Load(abs, {Dir("a1")});
  ASSERT_EQ(r.diagnostics.Total(), 1) << r.diagnostics.Format();
  EXPECT_EQ(r.diagnostics.Items()[0].message,
            "body 'thing': shape.mesh.file names a file that does not exist: '" + abs +
                "' (looked for " + abs + ")");
}

TEST_F(AssetPath, DirectoryOrFifoIsNamedAtTheMeshKey) {
  fs::create_directories(dir_ / "scene" / "dir.obj");
  LoadResult r = Load("dir.obj", {});
  ASSERT_EQ(r.diagnostics.Total(), 1) << r.diagnostics.Format();
  EXPECT_EQ(r.diagnostics.Items()[0].loc.line, 5);
  EXPECT_EQ(r.diagnostics.Items()[0].loc.col, 13);
  EXPECT_EQ(r.diagnostics.Items()[0].message,
            "body 'thing': mesh 'dir.obj' cannot be read as a mesh (it is a directory)");
  ASSERT_EQ(::mkfifo((dir_ / "scene" / "pipe.obj").c_str(), 0600), 0);
  r = Load("pipe.obj", {});  // used to block forever
  ASSERT_EQ(r.diagnostics.Total(), 1) << r.diagnostics.Format();
  EXPECT_EQ(r.diagnostics.Items()[0].message,
            "body 'thing': mesh 'pipe.obj' cannot be read as a mesh (it is not a regular file "
            "but a FIFO)");
}

TEST(asset_path, ColonSeparatedFolders) {
  EXPECT_EQ(AssetPathFolders("a:/b/c::d:"), (std::vector<std::string>{"a", "/b/c", "d"}));
  EXPECT_TRUE(AssetPathFolders("").empty());
  EXPECT_TRUE(AssetPathFolders(":::").empty());
}

}  // namespace
}  // namespace guidesim
