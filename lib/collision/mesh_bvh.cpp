#include "collision/mesh_bvh.h"

#include <algorithm>
#include <utility>

namespace guidesim::collision {

void MeshBvh::Build(std::shared_ptr<const TriMesh> mesh) {
  mesh_ = std::move(mesh);
  const size_t nt = mesh_->triangles.size();
  normals_.resize(nt);
  std::vector<Vec3> lo(nt), hi(nt), ctr(nt);
  for (size_t i = 0; i < nt; ++i) {
    const auto& t = mesh_->triangles[i];
    const Vec3& a = mesh_->vertices[t[0]];
    const Vec3& b = mesh_->vertices[t[1]];
    const Vec3& c = mesh_->vertices[t[2]];
    const Vec3 n = (b - a).cross(c - a);
    const double len = n.norm();
    normals_[i] = len > 0 ? Vec3(n / len) : Vec3(0, 0, 0);
    lo[i] = a.cwiseMin(b).cwiseMin(c);
    hi[i] = a.cwiseMax(b).cwiseMax(c);
    ctr[i] = (a + b + c) / 3;
    if (len > 0) order_.push_back(static_cast<int>(i));
  }
  nodes_.clear();
  if (!order_.empty()) BuildNode(0, static_cast<int>(order_.size()), lo, hi, ctr);
  BuildActiveEdges();
}

void MeshBvh::BuildActiveEdges() {
  const size_t nt = mesh_->triangles.size();
  active_edges_.assign(nt, 0);
  struct E {
    int v0, v1, tri, e;
    bool operator<(const E& o) const {
      if (v0 != o.v0) return v0 < o.v0;
      if (v1 != o.v1) return v1 < o.v1;
      if (tri != o.tri) return tri < o.tri;
      return e < o.e;
    }
  };
  std::vector<E> edges;
  for (int t : order_) {
    const auto& v = mesh_->triangles[t];
    for (int e = 0; e < 3; ++e) {
      const int a = v[e], b = v[(e + 1) % 3];
      edges.push_back({std::min(a, b), std::max(a, b), t, e});
    }
  }
  std::sort(edges.begin(), edges.end());
  for (size_t i = 0; i < edges.size();) {
    size_t j = i;
    while (j < edges.size() && edges[j].v0 == edges[i].v0 && edges[j].v1 == edges[i].v1) ++j;
    if (j - i != 2) {
      for (size_t k = i; k < j; ++k) active_edges_[edges[k].tri] |= uint8_t(1u << edges[k].e);
    } else {
      const E& x = edges[i];
      const E& y = edges[i + 1];
      const Vec3& nx = normals_[x.tri];
      const Vec3& ny = normals_[y.tri];
      // The vertex of y opposite the shared edge, against x's plane.
      const Vec3& opp = mesh_->vertices[mesh_->triangles[y.tri][(y.e + 2) % 3]];
      const Vec3& on_edge = mesh_->vertices[x.v0];
      const bool convex = nx.dot(opp - on_edge) < 0;
      if (convex && nx.dot(ny) < 0.9998) {
        active_edges_[x.tri] |= uint8_t(1u << x.e);
        active_edges_[y.tri] |= uint8_t(1u << y.e);
      }
    }
    i = j;
  }
}

bool MeshBvh::ActiveFeature(int t, const Vec3 (&w)[3], const Vec3& p) const {
  bool on_edge = false;
  for (int e = 0; e < 3; ++e) {
    const Vec3& a = w[e];
    const Vec3& b = w[(e + 1) % 3];
    const Vec3 ab = b - a;
    const double l2 = ab.squaredNorm();
    const double u = std::clamp((p - a).dot(ab) / l2, 0.0, 1.0);
    if ((a + u * ab - p).squaredNorm() <= 1e-12 * (1 + l2)) {
      on_edge = true;
      if (active_edges_[t] & (1u << e)) return true;
    }
  }
  return !on_edge;
}

int MeshBvh::BuildNode(int first, int count, const std::vector<Vec3>& lo,
                       const std::vector<Vec3>& hi, const std::vector<Vec3>& ctr) {
  const int index = static_cast<int>(nodes_.size());
  nodes_.push_back({});
  Vec3 blo = lo[order_[first]], bhi = hi[order_[first]];
  Vec3 clo = ctr[order_[first]], chi = clo;
  for (int i = first; i < first + count; ++i) {
    blo = blo.cwiseMin(lo[order_[i]]);
    bhi = bhi.cwiseMax(hi[order_[i]]);
    clo = clo.cwiseMin(ctr[order_[i]]);
    chi = chi.cwiseMax(ctr[order_[i]]);
  }
  nodes_[index].lo = blo;
  nodes_[index].hi = bhi;
  if (count <= 4) {
    nodes_[index].first = first;
    nodes_[index].count = count;
    return index;
  }
  int axis = 0;
  const Vec3 ext = chi - clo;
  if (ext.y() > ext[axis]) axis = 1;
  if (ext.z() > ext[axis]) axis = 2;
  const int mid = first + count / 2;
  std::nth_element(order_.begin() + first, order_.begin() + mid, order_.begin() + first + count,
                   [&](int a, int b) {
                     if (ctr[a][axis] != ctr[b][axis]) return ctr[a][axis] < ctr[b][axis];
                     return a < b;
                   });
  BuildNode(first, mid - first, lo, hi, ctr);
  const int right = BuildNode(mid, first + count - mid, lo, hi, ctr);
  nodes_[index].right = right;
  return index;
}

void MeshBvh::Query(const Vec3& qlo, const Vec3& qhi, std::vector<int>* out,
                    std::vector<int>* stack) const {
  out->clear();
  if (nodes_.empty()) return;
  stack->clear();
  stack->push_back(0);
  while (!stack->empty()) {
    const int i = stack->back();
    stack->pop_back();
    const Node& n = nodes_[i];
    if ((n.lo.array() > qhi.array()).any() || (n.hi.array() < qlo.array()).any()) continue;
    if (n.count > 0) {
      for (int k = n.first; k < n.first + n.count; ++k) out->push_back(order_[k]);
    } else {
      stack->push_back(n.right);
      stack->push_back(i + 1);
    }
  }
  std::sort(out->begin(), out->end());
}

}  // namespace guidesim::collision
