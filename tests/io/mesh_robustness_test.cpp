// Hostile mesh files never crash, hang, recurse without bound or blow up memory: each is
// refused with a clear message (or read, for the big-but-fine ones). Every input is generated
// here into a temporary folder. All tests sit in the suite `MeshRobustness`.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "io/mesh.h"
#include "temp_dir.h"

namespace guidesim {
namespace {

namespace fs = std::filesystem;

class MeshRobustness : public test::TempDirTest {
 protected:
  std::string Read(const std::string& path, const Vec3& scale = Vec3::Ones()) {
    mesh_ = TriMesh{};
    return ReadMeshFile(path, scale, &mesh_).message();
  }
  TriMesh mesh_;
};

// A tetrahedron as ASCII PLY whose last face is `last_face`.
std::string TetraPly(const std::string& last_face) {
  return "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
         "property float z\nelement face 4\nproperty list uchar int vertex_indices\n"
         "end_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n" +
         last_face + "\n";
}

// A glTF 2.0 whose nodes (and scene roots) are given as JSON text; mesh 0 is a tetrahedron
// (data in a base64 buffer).
std::string Gltf(const std::string& nodes_json, const std::string& scene_nodes = "[0]") {
  // 4 float32 vertices (48 bytes) and 12 uint16 indices (24 bytes), base64.
  const std::string buffer =
      "AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAAAAAAAAAAAAAAAIA/AAACAAEAAAABAAMAAAADAAIAAQACAAMA";
  return R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": )" + scene_nodes +
         R"(}], "buffers": [{"byteLength": 72, "uri": "data:application/octet-stream;base64,)" +
         buffer +
         R"("}], "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 48},
          {"buffer": 0, "byteOffset": 48, "byteLength": 24}],
  "accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3",
                 "min": [0, 0, 0], "max": [1, 1, 1]},
                {"bufferView": 1, "componentType": 5123, "count": 12, "type": "SCALAR"}],
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
  "nodes": )" + nodes_json + "}";
}

// A chain of `depth` nodes, each the child of the one before; the last holds the mesh.
std::string NodeChain(int depth) {
  std::string nodes = "[";
  for (int i = 0; i + 1 < depth; ++i) nodes += "{\"children\": [" + std::to_string(i + 1) + "]},";
  return nodes + "{\"mesh\": 0}]";
}

TEST_F(MeshRobustness, TheGltfHelperReadsBack) {
  ASSERT_EQ(Read(Write("tetra.gltf", Gltf(NodeChain(3)))), "");
  EXPECT_EQ(mesh_.vertices.size(), 4u);
  EXPECT_EQ(mesh_.triangles.size(), 4u);
  EXPECT_TRUE(CheckTopology(mesh_).closed());
}

TEST_F(MeshRobustness, OutOfRangeFaceIndexIsReportedNotACrash) {
  // Used to crash (SIGSEGV) inside assimp's post-processing.
  EXPECT_EQ(Read(Write("big.ply", TetraPly("3 1 2 99999999"))),
            "has a face that uses vertex 99999999, out of range (face 3 of mesh 0, which has 4 "
            "vertices)");
  EXPECT_TRUE(mesh_.triangles.empty());
  EXPECT_EQ(Read(Write("negative.ply", TetraPly("4 1 2 3 -5"))),
            "has a face that uses vertex -5, out of range (face 3 of mesh 0, which has 4 "
            "vertices)");
  // The same file with a valid last face reads.
  EXPECT_EQ(Read(Write("ok.ply", TetraPly("3 1 2 3"))), "");
  EXPECT_EQ(mesh_.triangles.size(), 4u);
}

TEST_F(MeshRobustness, DeeplyNestedGltfNodesAreRefusedBeforeAssimp) {
  // 20000 nested nodes used to overflow the stack inside assimp's glTF reader.
  EXPECT_EQ(Read(Write("deep.gltf", Gltf(NodeChain(20000)))),
            "has its scene graph nested 20000 nodes deep (the limit is 1000)");
  // At the limit it reads (our own walk of the node tree is iterative).
  EXPECT_EQ(Read(Write("limit.gltf", Gltf(NodeChain(kMaxMeshNodeDepth)))), "");
  EXPECT_EQ(mesh_.triangles.size(), 4u);
  EXPECT_EQ(Read(Write("over.gltf", Gltf(NodeChain(kMaxMeshNodeDepth + 1)))),
            "has its scene graph nested 1001 nodes deep (the limit is 1000)");
}

TEST_F(MeshRobustness, GlbIsPrescannedToo) {
  const std::string json = Gltf(NodeChain(5000));
  std::string glb = "glTF";
  auto u32 = [&glb](std::uint32_t v) {
    for (int i = 0; i < 4; ++i) glb.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
  };
  const std::string padded = json + std::string((4 - json.size() % 4) % 4, ' ');
  u32(2);
  u32(static_cast<std::uint32_t>(12 + 8 + padded.size()));
  u32(static_cast<std::uint32_t>(padded.size()));
  u32(0x4E4F534Au);  // "JSON"
  glb += padded;
  EXPECT_EQ(Read(Write("deep.glb", glb)),
            "has its scene graph nested 5000 nodes deep (the limit is 1000)");
}

TEST_F(MeshRobustness, Gltf1NamedNodesArePrescannedToo) {
  // glTF 1.0: "nodes" is an object of named nodes whose children are names; "nodes" also
  // appears first inside "scenes".
  std::string nodes = "{";
  for (int i = 0; i < 3000; ++i) {
    nodes += std::string(i ? "," : "") + "\"n" + std::to_string(i) + "\": {" +
             (i + 1 < 3000 ? "\"children\": [\"n" + std::to_string(i + 1) + "\"]" : "") + "}";
  }
  nodes += "}";
  const std::string text = R"({"asset": {"version": "1.0"}, "scene": "s",
    "scenes": {"s": {"nodes": ["n0"]}}, "nodes": )" + nodes + "}";
  EXPECT_EQ(Read(Write("deep1.gltf", text)),
            "has its scene graph nested 3000 nodes deep (the limit is 1000)");
}

// A Collada file with `depth` nested nodes around one triangle.
std::string Collada(int depth) {
  std::string nodes, ends;
  for (int i = 0; i < depth; ++i) {
    nodes += "<node id=\"n" + std::to_string(i) + "\">";
    ends += "</node>";
  }
  return R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
<asset><unit name="meter" meter="1"/><up_axis>Y_UP</up_axis></asset>
<!-- a comment <with <no> nesting -->
<library_geometries><geometry id="g"><mesh>
<source id="p"><float_array id="pa" count="9">0 0 0 1 0 0 0 1 0</float_array>
<technique_common><accessor source="#pa" count="3" stride="3"><param name="X" type="float"/>
<param name="Y" type="float"/><param name="Z" type="float"/></accessor></technique_common>
</source><vertices id="v"><input semantic="POSITION" source="#p"/></vertices>
<triangles count="1"><input semantic="VERTEX" source="#v" offset="0"/><p>0 1 2</p></triangles>
</mesh></geometry></library_geometries>
<library_visual_scenes><visual_scene id="s">)" +
         nodes + R"(<instance_geometry url="#g"/>)" + ends +
         R"(</visual_scene></library_visual_scenes>
<scene><instance_visual_scene url="#s"/></scene></COLLADA>
)";
}

TEST_F(MeshRobustness, DeeplyNestedXmlIsRefusedBeforeAssimp) {
  // 100000 nested Collada nodes used to overflow the stack inside assimp.
  EXPECT_EQ(Read(Write("deep.dae", Collada(100000))),
            "has its XML nested 100003 elements deep (the limit is 1000)");
  ASSERT_EQ(Read(Write("shallow.dae", Collada(900))), "");
  EXPECT_EQ(mesh_.triangles.size(), 1u);
}

TEST_F(MeshRobustness, NodeCountLimitIsChecked) {
  std::string nodes = "[{\"mesh\": 0}";
  for (long long i = 1; i <= kMaxMeshNodes; ++i) nodes += ",{}";
  nodes += "]";
  EXPECT_EQ(Read(Write("many.gltf", Gltf(nodes))),
            "has too many scene-graph nodes (1000001; the limit is 1000000)");
}

TEST_F(MeshRobustness, GltfNodeCycleIsRefused) {
  EXPECT_EQ(Read(Write("cycle.gltf", Gltf(R"([{"children": [1]}, {"children": [2]},
                                             {"mesh": 0, "children": [0]}])"))),
            "has a scene-graph node that is its own ancestor (node 0)");
}

TEST_F(MeshRobustness, DeeplyNestedJsonIsRefused) {
  // rapidjson (inside assimp) recurses on nesting: 200000 levels used to overflow the stack.
  const std::string text = R"({"asset": {"version": "2.0"}, "extras": )" +
                           std::string(200000, '[') + std::string(200000, ']') + "}";
  EXPECT_EQ(Read(Write("deepjson.gltf", text)),
            "has its glTF JSON nested 200001 levels deep (the limit is 1000)");
}

TEST_F(MeshRobustness, InstancesCountTowardsTheTriangleLimit) {
  // 2501 nodes x 4000 triangles: a small file that used to expand to 10 million triangles
  // (an inst.gltf of 100000 nodes x 1000 triangles: bad_alloc after 2 GB and 39 s).
  std::string nodes = "[", roots = "[";
  for (int i = 0; i < 2501; ++i) {
    nodes += std::string(i ? "," : "") + "{\"mesh\": 0}";
    roots += std::string(i ? "," : "") + std::to_string(i);
  }
  nodes += "]";
  roots += "]";
  // Mesh 0: 1000 primitives, each the tetrahedron (4 triangles): 4000 triangles per node.
  std::string prims = "[";
  for (int i = 0; i < 1000; ++i) {
    prims += std::string(i ? "," : "") + R"({"attributes": {"POSITION": 0}, "indices": 1})";
  }
  prims += "]";
  std::string text = Gltf(nodes, roots);
  const std::string one = R"("meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}])";
  ASSERT_NE(text.find(one), std::string::npos);
  text.replace(text.find(one), one.size(), "\"meshes\": [{\"primitives\": " + prims + "}]");
  EXPECT_EQ(Read(Write("instances.gltf", text)),
            "has too many triangles (more than 10000000 once triangulated, counting every "
            "instance; the limit is 10000000)");
}

TEST_F(MeshRobustness, NonRegularFilesAreRefusedWithoutBlocking) {
  // /dev/zero used to be "a file that does not exist"; read, it never ends.
  EXPECT_EQ(Read("/dev/zero"),
            "cannot be read as a mesh (it is not a regular file but a character device)");
  fs::create_directories(dir_ / "folder.obj");
  EXPECT_EQ(Read((dir_ / "folder.obj").string()), "cannot be read as a mesh (it is a directory)");
  const std::string fifo = (dir_ / "pipe.obj").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // Used to block forever in open().
  EXPECT_EQ(Read(fifo), "cannot be read as a mesh (it is not a regular file but a FIFO)");
  EXPECT_EQ(Read((dir_ / "missing.obj").string()), "cannot be read as a mesh (no such file)");
  EXPECT_EQ(Read(Write("empty.obj", "")), "cannot be read as a mesh (the file is empty)");
}

TEST_F(MeshRobustness, FilesBesideAGltfAreCheckedToo) {
  const std::string fifo = (dir_ / "data.bin").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::string text = Gltf(NodeChain(1));
  const size_t at = text.find("data:application");
  text.replace(at, text.find('"', at) - at, "data.bin");
  const std::string error = Read(Write("external.gltf", text));
  EXPECT_NE(error.find("cannot read 'data.bin': it is not a regular file but a FIFO"),
            std::string::npos)
      << error;
}

TEST_F(MeshRobustness, FileSizeLimitIsChecked) {
  // A sparse file just past the limit: refused from its size, without reading it.
  const std::string path = (dir_ / "huge.stl").string();
  {
    std::ofstream f(path, std::ios::binary);
    f.seekp(kMaxMeshFileBytes);
    f.put('x');
  }
  EXPECT_EQ(Read(path), "cannot be read as a mesh (it is 536870913 bytes, more than the limit "
                        "of 536870912 bytes (512 MiB))");
}

TEST_F(MeshRobustness, NonFiniteAndFarCoordinatesAreNamed) {
  const std::string tetra_faces = "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
  // Used to say "has no triangles".
  EXPECT_EQ(Read(Write("nan.obj", "v nan 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n" + tetra_faces)),
            "has a vertex with a coordinate that is not a finite number ([nan, 0, 0])");
  std::string inf = TetraPly("3 1 2 3");
  inf.replace(inf.find("0 0 1\n"), 5, "0 0 inf");  // the fourth vertex
  EXPECT_EQ(Read(Write("inf.ply", inf)),
            "has a vertex with a coordinate that is not a finite number ([0, 0, inf])");
  EXPECT_EQ(Read(Write("far.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 2e6\n" + tetra_faces)),
            "has a vertex too far from its origin ([0, 0, 2e+06] m after scale; the limit is "
            "1e+06 m on each axis)");
  // Within the limit in the file, past it once scaled.
  const std::string ok = Write("ok.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n" + tetra_faces);
  EXPECT_EQ(Read(ok), "");
  EXPECT_EQ(Read(ok, Vec3(1, 1, 3e6)),
            "has a vertex too far from its origin ([0, 0, 3e+06] m after scale; the limit is "
            "1e+06 m on each axis)");
  // An unused far vertex does not matter.
  EXPECT_EQ(Read(Write("unused.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nv 9e9 0 0\n" +
                                         tetra_faces)),
            "");
}

TEST_F(MeshRobustness, HugePolygonIsFanTriangulatedInLinearTime) {
  // A 50000-corner polygon took 17 s of CPU in assimp's ear clipping; it is now fanned.
  const int n = 50000;
  std::string obj;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * kPi * i / n;
    obj += "v " + std::to_string(std::cos(a)) + " " + std::to_string(std::sin(a)) + " 0\n";
  }
  obj += "f";
  for (int i = 1; i <= n; ++i) obj += " " + std::to_string(i);
  obj += "\n";
  ASSERT_EQ(Read(Write("disc.obj", obj)), "");
  EXPECT_EQ(mesh_.triangles.size(), static_cast<size_t>(n - 2));
  double area = 0;
  for (const auto& t : mesh_.triangles) {
    area += 0.5 * (mesh_.vertices[t[1]] - mesh_.vertices[t[0]])
                      .cross(mesh_.vertices[t[2]] - mesh_.vertices[t[0]])
                      .z();
  }
  EXPECT_NEAR(area, kPi, 1e-3);
  // Small polygons still go through assimp's triangulation (a quad: two triangles).
  ASSERT_EQ(Read(Write("quad.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n")), "");
  EXPECT_EQ(mesh_.triangles.size(), 2u);
}

TEST_F(MeshRobustness, FromMemory) {
  const std::string cube = "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\n"
                           "v 1 1 1\nv -1 1 1\nf 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\n"
                           "f 3 4 8 7\nf 4 1 5 8\n";
  TriMesh m;
  ASSERT_EQ(ReadMeshFromMemory(cube, ".OBJ", Vec3::Ones(), &m).message(), "");
  EXPECT_EQ(m.vertices.size(), 8u);
  EXPECT_EQ(m.triangles.size(), 12u);
  EXPECT_TRUE(CheckTopology(m).closed());
  EXPECT_NEAR(std::abs(SignedVolume(m)), 8, 1e-12);
  // Same answers as from a file.
  EXPECT_EQ(ReadMeshFromMemory(TetraPly("3 1 2 99999999"), "ply", Vec3::Ones(), &m).message(),
            "has a face that uses vertex 99999999, out of range (face 3 of mesh 0, which has 4 "
            "vertices)");
  EXPECT_EQ(ReadMeshFromMemory(Gltf(NodeChain(20000)), "gltf", Vec3::Ones(), &m).message(),
            "has its scene graph nested 20000 nodes deep (the limit is 1000)");
  // No file beside it is opened.
  std::string text = Gltf(NodeChain(1));
  const size_t at = text.find("data:application");
  text.replace(at, text.find('"', at) - at, "data.bin");
  const std::string error = ReadMeshFromMemory(text, "gltf", Vec3::Ones(), &m).message();
  EXPECT_NE(error.find("files beside a mesh read from memory are not opened"), std::string::npos)
      << error;
  // A PLY header that never ends used to make assimp loop forever.
  EXPECT_EQ(ReadMeshFromMemory("ply\nformat ascii 1.0\ncomment end_header\nelement vertex 9\n",
                               "ply", Vec3::Ones(), &m)
                .message(),
            "cannot be read as a mesh (its PLY header has no end_header line)");
  // Garbage of every supported format: an error, never a crash.
  for (const char* ext : {"obj", "stl", "ply", "gltf", "glb", "off", ""}) {
    for (const std::string& bytes :
         {std::string("\x01\x02garbage"), std::string("ply\nformat ascii 1.0\nelement vertex 99\n"),
          std::string("glTF\x02\0\0\0\xff\xff\xff\xff", 12), std::string("{\"nodes\": [")}) {
      EXPECT_NE(ReadMeshFromMemory(bytes, ext, Vec3::Ones(), &m).message(), "") << ext;
      EXPECT_TRUE(m.triangles.empty());
    }
  }
}

// A subdivided icosahedron on the unit sphere, as binary PLY.
std::string Icosphere(int levels, size_t* triangles) {
  const double t = (1 + std::sqrt(5.0)) / 2;
  std::vector<Vec3> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                         {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<std::array<int, 3>> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                       {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                       {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                       {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto m = [&](int a, int b) {
      auto [it, inserted] = mid.emplace(std::minmax(a, b), static_cast<int>(v.size()));
      if (inserted) v.push_back((v[a] + v[b]) / 2);
      return it->second;
    };
    std::vector<std::array<int, 3>> g;
    for (const auto& [a, b, c] : f) {
      const int ab = m(a, b), bc = m(b, c), ca = m(c, a);
      g.push_back({a, ab, ca});
      g.push_back({b, bc, ab});
      g.push_back({c, ca, bc});
      g.push_back({ab, bc, ca});
    }
    f = std::move(g);
  }
  std::string out = "ply\nformat binary_little_endian 1.0\nelement vertex " +
                    std::to_string(v.size()) +
                    "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
                    std::to_string(f.size()) +
                    "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const Vec3& p : v) {
    const Vec3 q = p.normalized();
    for (int k = 0; k < 3; ++k) {
      const float x = static_cast<float>(q[k]);
      out.append(reinterpret_cast<const char*>(&x), 4);
    }
  }
  for (const auto& tri : f) {
    out.push_back(3);
    out.append(reinterpret_cast<const char*>(tri.data()), 12);
  }
  *triangles = f.size();
  return out;
}

TEST_F(MeshRobustness, FineSphereReadsAndHullsWithinTolerance) {
  size_t n = 0;
  const std::string path = Write("sphere.ply", Icosphere(6, &n));  // 81920 triangles
  ASSERT_EQ(Read(path), "");
  EXPECT_EQ(mesh_.triangles.size(), n);
  const MeshTopology topo = CheckTopology(mesh_);
  EXPECT_TRUE(topo.closed());
  TriMesh hull;
  ASSERT_EQ(ConvexHull(mesh_.vertices, &hull).message(), "");
  EXPECT_TRUE(CheckTopology(hull).closed());
  EXPECT_LE(hull.vertices.size(), mesh_.vertices.size());
  // Every vertex is inside the hull or within the tolerance outside it: the volumes agree.
  const double v_mesh = SignedVolume(mesh_), v_hull = SignedVolume(hull);
  EXPECT_NEAR(v_hull, v_mesh, 10 * kHullTolerance * 2 * std::sqrt(3.0) * 4 * kPi);
  EXPECT_LE(v_hull, v_mesh * (1 + 1e-9));
}

}  // namespace
}  // namespace guidesim
