#include "io/mesh.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <array>
#include <assimp/Importer.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <unordered_map>
#include <utility>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

namespace guidesim {
namespace {

using Edge = std::pair<int, int>;

// Position key for exact welding (+0 and -0 are the same point).
struct PositionKey {
  double x, y, z;
  bool operator<(const PositionKey& o) const {
    if (x != o.x) return x < o.x;
    if (y != o.y) return y < o.y;
    return z < o.z;
  }
};
PositionKey KeyOf(const Vec3& p) { return {p.x() + 0.0, p.y() + 0.0, p.z() + 0.0}; }

void AppendNode(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent,
                TriMesh* out) {
  const aiMatrix4x4 transform = parent * node.mTransformation;
  const bool mirrored = transform.Determinant() < 0;
  for (unsigned m = 0; m < node.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[m]];
    const int base = static_cast<int>(out->vertices.size());
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D p = transform * mesh.mVertices[v];
      out->vertices.emplace_back(p.x, p.y, p.z);
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines
      std::array<int, 3> t{base + static_cast<int>(face.mIndices[0]),
                           base + static_cast<int>(face.mIndices[1]),
                           base + static_cast<int>(face.mIndices[2])};
      if (mirrored) std::swap(t[1], t[2]);
      out->triangles.push_back(t);
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) {
    AppendNode(scene, *node.mChildren[c], transform, out);
  }
}

// A FILE* that collects what qhull writes (its error messages).
class MemoryStream {
 public:
  MemoryStream() : file_(open_memstream(&data_, &size_)) {}
  ~MemoryStream() {
    if (file_ != nullptr) std::fclose(file_);
    std::free(data_);
  }
  MemoryStream(const MemoryStream&) = delete;
  MemoryStream& operator=(const MemoryStream&) = delete;
  FILE* file() const { return file_; }
  std::string Text() {
    if (file_ == nullptr) return "";
    std::fflush(file_);
    return data_ == nullptr ? std::string() : std::string(data_, size_);
  }

 private:
  char* data_ = nullptr;
  size_t size_ = 0;
  FILE* file_ = nullptr;
};

// The first line of qhull's message, without its "QH6154 Qhull precision error: " style tag.
std::string FirstLine(const std::string& text) {
  std::string line = text.substr(0, text.find('\n'));
  while (!line.empty() && (line.back() == ' ' || line.back() == '\r')) line.pop_back();
  return line;
}

}  // namespace

std::string ReadMeshFile(const std::string& path, const Vec3& scale, TriMesh* out) {
  *out = TriMesh{};
  Assimp::Importer importer;
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                              aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType);
  if (scene == nullptr || scene->mRootNode == nullptr) {
    std::string reason = importer.GetErrorString();
    while (!reason.empty() && (reason.back() == '\n' || reason.back() == ' ')) reason.pop_back();
    return "cannot be read as a mesh" + (reason.empty() ? std::string() : " (" + reason + ")");
  }
  TriMesh raw;
  AppendNode(*scene, *scene->mRootNode, aiMatrix4x4(), &raw);
  for (Vec3& v : raw.vertices) v = v.cwiseProduct(scale);
  // A negative scale component mirrors the mesh too.
  if (scale.x() * scale.y() * scale.z() < 0) FlipTriangles(&raw);
  *out = WeldVertices(raw);
  if (out->triangles.empty()) return "has no triangles";
  return "";
}

TriMesh WeldVertices(const TriMesh& mesh) {
  TriMesh out;
  std::map<PositionKey, int> index_of;
  std::vector<int> remap(mesh.vertices.size(), -1);
  auto map_vertex = [&](int i) {
    if (remap[i] >= 0) return remap[i];
    auto [it, inserted] =
        index_of.emplace(KeyOf(mesh.vertices[i]), static_cast<int>(out.vertices.size()));
    if (inserted) out.vertices.push_back(mesh.vertices[i]);
    remap[i] = it->second;
    return it->second;
  };
  out.triangles.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) {
    const std::array<int, 3> w{map_vertex(t[0]), map_vertex(t[1]), map_vertex(t[2])};
    if (w[0] == w[1] || w[1] == w[2] || w[2] == w[0]) continue;
    out.triangles.push_back(w);
  }
  return out;
}

MeshTopology CheckTopology(const TriMesh& mesh) {
  // For each undirected edge (lo, hi): how many triangles run it lo->hi and hi->lo.
  std::map<Edge, std::array<int, 2>> uses;
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      if (a < b) {
        ++uses[{a, b}][0];
      } else {
        ++uses[{b, a}][1];
      }
    }
  }
  MeshTopology topo;
  for (const auto& [edge, n] : uses) {
    const int total = n[0] + n[1];
    if (total == 1) {
      ++topo.open_edges;
    } else if (total > 2) {
      ++topo.non_manifold_edges;
    } else if (n[0] != 1) {
      ++topo.flipped_edges;
    }
  }
  return topo;
}

double SignedVolume(const TriMesh& mesh) {
  if (mesh.vertices.empty()) return 0;
  // About the first vertex: smaller terms, less cancellation far from the origin.
  const Vec3 o = mesh.vertices.front();
  double six_v = 0;
  for (const auto& t : mesh.triangles) {
    const Vec3 a = mesh.vertices[t[0]] - o, b = mesh.vertices[t[1]] - o,
               c = mesh.vertices[t[2]] - o;
    six_v += a.dot(b.cross(c));
  }
  return six_v / 6.0;
}

void FlipTriangles(TriMesh* mesh) {
  for (auto& t : mesh->triangles) std::swap(t[1], t[2]);
}

std::string ConvexHull(const std::vector<Vec3>& points, TriMesh* out) {
  *out = TriMesh{};
  // Distinct points first: qhull needs 4 affinely independent ones.
  std::map<PositionKey, int> distinct;
  for (const Vec3& p : points) distinct.emplace(KeyOf(p), 0);
  if (distinct.size() < 4) {
    return "its convex hull is flat (" + std::to_string(distinct.size()) +
           " distinct vertices; a solid needs at least 4 not in one plane)";
  }
  std::vector<coordT> coords;
  coords.reserve(3 * points.size());
  for (const Vec3& p : points) coords.insert(coords.end(), {p.x(), p.y(), p.z()});

  MemoryStream errors;
  qhT qh_storage;
  qhT* qh = &qh_storage;
  qh_zero(qh, errors.file());
  char command[] = "qhull";  // default: merged coplanar facets (C-0), no output
  const int exit_code = qh_new_qhull(qh, 3, static_cast<int>(points.size()), coords.data(),
                                     /*ismalloc=*/False, command, nullptr, errors.file());
  std::string error;
  if (exit_code != 0) {
    const std::string text = errors.Text();
    if (exit_code == qh_ERRsingular || text.find("flat") != std::string::npos ||
        text.find("singular") != std::string::npos) {
      error = "its convex hull is flat (all vertices lie in one plane or on one line)";
    } else {
      error = "qhull cannot build its convex hull (" + FirstLine(text) + ")";
    }
  } else {
    // Hull vertices in the order of the input points (deterministic).
    std::map<int, int> hull_index;  // input point id -> hull vertex
    std::vector<std::vector<int>> faces;
    for (facetT* facet = qh->facet_list; facet != nullptr && facet->next != nullptr;
         facet = facet->next) {
      if (facet->upperdelaunay) continue;
      setT* vertices = facet->vertices;
      const int n = qh_setsize(qh, vertices);
      std::vector<int> ids;
      for (int i = 0; i < n; ++i) {
        const auto* vertex = static_cast<const vertexT*>(vertices->e[i].p);
        ids.push_back(qh_pointid(qh, vertex->point));
      }
      // Sort the facet's vertices counter-clockwise about its outward normal.
      const Vec3 normal(facet->normal[0], facet->normal[1], facet->normal[2]);
      Vec3 centre = Vec3::Zero();
      for (int id : ids) centre += points[id];
      centre /= static_cast<double>(ids.size());
      const Vec3 u = (points[ids[0]] - centre).normalized();
      const Vec3 v = normal.cross(u);
      std::vector<std::pair<double, int>> around;
      for (int id : ids) {
        const Vec3 d = points[id] - centre;
        around.emplace_back(std::atan2(d.dot(v), d.dot(u)), id);
      }
      std::sort(around.begin(), around.end());
      std::vector<int> ring;
      for (const auto& [angle, id] : around) ring.push_back(id);
      for (int id : ring) hull_index.emplace(id, 0);
      faces.push_back(std::move(ring));
    }
    int next = 0;
    for (auto& [id, index] : hull_index) {
      index = next++;
      out->vertices.push_back(points[id]);
    }
    for (const std::vector<int>& ring : faces) {
      for (size_t k = 1; k + 1 < ring.size(); ++k) {
        out->triangles.push_back(
            {hull_index[ring[0]], hull_index[ring[k]], hull_index[ring[k + 1]]});
      }
    }
  }
  qh_freeqhull(qh, !qh_ALL);
  int current_long = 0, total_long = 0;
  qh_memfreeshort(qh, &current_long, &total_long);
  if (!error.empty()) return error;

  // A hull thinner than round-off is flat too.
  Vec3 lo = points.front(), hi = points.front();
  for (const Vec3& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double diagonal = (hi - lo).norm();
  if (out->triangles.empty() || SignedVolume(*out) <= 1e-12 * diagonal * diagonal * diagonal) {
    *out = TriMesh{};
    return "its convex hull is flat (it has no volume)";
  }
  return "";
}

}  // namespace guidesim
