#pragma once
// Internal to lib/collision: the bounding-volume hierarchy of a static triangle mesh
// (`collision: mesh`), which finds the candidate triangles of a convex shape near it, and the
// mesh's active edges, which keep a shape sliding over a flat or concave edge from catching
// on it. Built once per mesh shape; queried by the mesh pair routine of pair_dispatch.cpp.
#include <cstdint>
#include <memory>
#include <vector>

#include "math/trimesh.h"
#include "math/types.h"

namespace guidesim::collision {

// An AABB tree over the triangles of a mesh, in the mesh's own frame: median splits along
// the longest axis of the triangle centres, leaves of at most 4 triangles. Degenerate
// triangles (zero area) are left out.
class MeshBvh {
 public:
  struct Node {
    Vec3 lo{0, 0, 0}, hi{0, 0, 0};
    int right = -1;            // inner node: left child is the next node, right child here
    int first = 0, count = 0;  // leaf: range in `order`
  };

  // Builds the tree and the active edges of `mesh` (kept alive by this).
  void Build(std::shared_ptr<const TriMesh> mesh);
  // True when the mesh has no triangle with an area (the shape is then left out).
  bool empty() const { return nodes_.empty(); }

  // Triangles whose boxes overlap [qlo, qhi] (mesh frame), ascending, into *out; `stack` is
  // scratch space.
  void Query(const Vec3& qlo, const Vec3& qhi, std::vector<int>* out,
             std::vector<int>* stack) const;

  // The bounds of the whole mesh (mesh frame); zero when empty.
  Vec3 Lo() const { return nodes_.empty() ? Vec3::Zero() : nodes_[0].lo; }
  Vec3 Hi() const { return nodes_.empty() ? Vec3::Zero() : nodes_[0].hi; }

  const TriMesh& mesh() const { return *mesh_; }
  // Unit normal of triangle t (mesh frame; zero for a degenerate triangle).
  const Vec3& normal(int t) const { return normals_[t]; }
  // Bit e set: edge (v[e], v[e + 1]) of triangle t is active (see ActiveFeature).
  std::uint8_t active_edges(int t) const { return active_edges_[t]; }

  // Whether contact point p on triangle t (world corners w) with a normal other than the
  // face normal is allowed: not when p lies only on inactive edges. An edge is active when it
  // is a boundary or non-manifold edge, or a convex edge bent by more than about 1 degree;
  // flat and concave edges leave their contacts to the neighbouring faces (Jolt's active
  // edges).
  bool ActiveFeature(int t, const Vec3 (&w)[3], const Vec3& p) const;

 private:
  void BuildActiveEdges();
  int BuildNode(int first, int count, const std::vector<Vec3>& lo, const std::vector<Vec3>& hi,
                const std::vector<Vec3>& ctr);

  std::shared_ptr<const TriMesh> mesh_;
  std::vector<Vec3> normals_;  // per triangle, unit (zero for degenerate triangles)
  std::vector<Node> nodes_;
  std::vector<int> order_;                  // triangle indices, leaves' ranges into it
  std::vector<std::uint8_t> active_edges_;  // per triangle: bit e for edge (v[e], v[e + 1])
};

}  // namespace guidesim::collision
