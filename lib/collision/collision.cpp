// CollisionWorld: geometry per body, a hash-grid broadphase, analytic planes, static
// triangle meshes through their own AABB tree, and the narrowphase of narrowphase.cpp.
#include "collision/collision.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>

#include "collision/narrowphase.h"

namespace guidesim {

using collision::ContactPoint;
using collision::ConvexGeom;
using collision::GeomKind;
using collision::HullData;
using collision::Placed;

namespace {

// A static triangle mesh with an AABB tree over its triangles (in the mesh's frame).
struct MeshData {
  struct Node {
    Vec3 lo{0, 0, 0}, hi{0, 0, 0};
    int right = -1;  // inner node: left child is the next node, right child here
    int first = 0, count = 0;  // leaf: range in `order`
  };
  std::shared_ptr<const TriMesh> mesh;
  std::vector<Vec3> normals;  // per triangle, unit (zero for degenerate triangles)
  std::vector<Node> nodes;
  std::vector<int> order;

  void Build(std::shared_ptr<const TriMesh> m) {
    mesh = std::move(m);
    const size_t nt = mesh->triangles.size();
    normals.resize(nt);
    std::vector<Vec3> lo(nt), hi(nt), ctr(nt);
    for (size_t i = 0; i < nt; ++i) {
      const auto& t = mesh->triangles[i];
      const Vec3& a = mesh->vertices[t[0]];
      const Vec3& b = mesh->vertices[t[1]];
      const Vec3& c = mesh->vertices[t[2]];
      const Vec3 n = (b - a).cross(c - a);
      const double len = n.norm();
      normals[i] = len > 0 ? Vec3(n / len) : Vec3(0, 0, 0);
      lo[i] = a.cwiseMin(b).cwiseMin(c);
      hi[i] = a.cwiseMax(b).cwiseMax(c);
      ctr[i] = (a + b + c) / 3;
      if (len > 0) order.push_back(static_cast<int>(i));
    }
    nodes.clear();
    if (!order.empty()) BuildNode(0, static_cast<int>(order.size()), lo, hi, ctr);
    BuildActiveEdges();
  }

  // An edge is active (may give contacts with normals other than the face normal) when it is
  // a boundary or non-manifold edge, or a convex edge bent by more than about 1 degree; flat
  // and concave edges leave their contacts to the neighbouring faces (Jolt's active edges).
  std::vector<uint8_t> active_edges;  // per triangle: bit e for edge (v[e], v[e + 1])

  void BuildActiveEdges() {
    const size_t nt = mesh->triangles.size();
    active_edges.assign(nt, 0);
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
    for (int t : order) {
      const auto& v = mesh->triangles[t];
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
        for (size_t k = i; k < j; ++k) active_edges[edges[k].tri] |= uint8_t(1u << edges[k].e);
      } else {
        const E& x = edges[i];
        const E& y = edges[i + 1];
        const Vec3& nx = normals[x.tri];
        const Vec3& ny = normals[y.tri];
        // The vertex of y opposite the shared edge, against x's plane.
        const Vec3& opp = mesh->vertices[mesh->triangles[y.tri][(y.e + 2) % 3]];
        const Vec3& on_edge = mesh->vertices[x.v0];
        const bool convex = nx.dot(opp - on_edge) < 0;
        if (convex && nx.dot(ny) < 0.9998) {
          active_edges[x.tri] |= uint8_t(1u << x.e);
          active_edges[y.tri] |= uint8_t(1u << y.e);
        }
      }
      i = j;
    }
  }

  // Whether contact point p on triangle t with a normal other than the face normal is
  // allowed: not when p lies only on inactive edges.
  bool ActiveFeature(int t, const Vec3 (&w)[3], const Vec3& p) const {
    bool on_edge = false;
    for (int e = 0; e < 3; ++e) {
      const Vec3& a = w[e];
      const Vec3& b = w[(e + 1) % 3];
      const Vec3 ab = b - a;
      const double l2 = ab.squaredNorm();
      const double u = std::clamp((p - a).dot(ab) / l2, 0.0, 1.0);
      if ((a + u * ab - p).squaredNorm() <= 1e-12 * (1 + l2)) {
        on_edge = true;
        if (active_edges[t] & (1u << e)) return true;
      }
    }
    return !on_edge;
  }

  int BuildNode(int first, int count, const std::vector<Vec3>& lo, const std::vector<Vec3>& hi,
                const std::vector<Vec3>& ctr) {
    const int index = static_cast<int>(nodes.size());
    nodes.push_back({});
    Vec3 blo = lo[order[first]], bhi = hi[order[first]];
    Vec3 clo = ctr[order[first]], chi = clo;
    for (int i = first; i < first + count; ++i) {
      blo = blo.cwiseMin(lo[order[i]]);
      bhi = bhi.cwiseMax(hi[order[i]]);
      clo = clo.cwiseMin(ctr[order[i]]);
      chi = chi.cwiseMax(ctr[order[i]]);
    }
    nodes[index].lo = blo;
    nodes[index].hi = bhi;
    if (count <= 4) {
      nodes[index].first = first;
      nodes[index].count = count;
      return index;
    }
    int axis = 0;
    const Vec3 ext = chi - clo;
    if (ext.y() > ext[axis]) axis = 1;
    if (ext.z() > ext[axis]) axis = 2;
    const int mid = first + count / 2;
    std::nth_element(order.begin() + first, order.begin() + mid, order.begin() + first + count,
                     [&](int a, int b) {
                       if (ctr[a][axis] != ctr[b][axis]) return ctr[a][axis] < ctr[b][axis];
                       return a < b;
                     });
    BuildNode(first, mid - first, lo, hi, ctr);
    const int right = BuildNode(mid, first + count - mid, lo, hi, ctr);
    nodes[index].right = right;
    return index;
  }

  // Triangles whose boxes overlap [qlo, qhi] (mesh frame), ascending.
  void Query(const Vec3& qlo, const Vec3& qhi, std::vector<int>* out,
             std::vector<int>* stack) const {
    out->clear();
    if (nodes.empty()) return;
    stack->clear();
    stack->push_back(0);
    while (!stack->empty()) {
      const int i = stack->back();
      stack->pop_back();
      const Node& n = nodes[i];
      if ((n.lo.array() > qhi.array()).any() || (n.hi.array() < qlo.array()).any()) continue;
      if (n.count > 0) {
        for (int k = n.first; k < n.first + n.count; ++k) out->push_back(order[k]);
      } else {
        stack->push_back(n.right);
        stack->push_back(i + 1);
      }
    }
    std::sort(out->begin(), out->end());
  }

  Vec3 Lo() const { return nodes.empty() ? Vec3::Zero() : nodes[0].lo; }
  Vec3 Hi() const { return nodes.empty() ? Vec3::Zero() : nodes[0].hi; }
};

enum class GeomType { kConvex, kPlane, kMesh };

struct Geom {
  GeomType type = GeomType::kConvex;
  int body = -1;
  int child = -1;  // compound child index, -1 for the body's own shape
  bool is_static = false;
  bool has_local = false;  // bodyFromGeom is not the identity
  Vec3 local_p{0, 0, 0};
  Mat3 local_R = Mat3::Identity();
  ConvexGeom convex;
  Vec3 plane_n{0, 1, 0};
  double plane_d = 0;
  int mesh = -1;
};

}  // namespace

struct CollisionWorld::Impl {
  const Model& model;
  std::vector<Geom> geoms;
  std::vector<std::unique_ptr<HullData>> hulls;
  std::vector<collision::FclGeomPtr> fcl;
  std::vector<std::unique_ptr<MeshData>> meshes;
  std::vector<int> planes;  // geom indices
  std::vector<std::vector<int>> ignore;  // per body a, sorted bodies b > a

  // Per-query buffers, reused.
  std::vector<Vec3> wp;
  std::vector<Mat3> wr;
  std::vector<char> on;
  std::vector<Vec3> lo, hi;
  std::vector<int> items;  // geometries in the broadphase this call, ascending
  struct Cells {
    int lo[3], hi[3];
  };
  std::vector<Cells> cells;  // per item
  std::vector<double> extents;
  std::vector<int> large;  // items spanning too many cells: tested against all
  struct Slot {
    uint64_t key;
    int head;
  };
  std::vector<Slot> table;
  struct Entry {
    int item, next;
  };
  std::vector<Entry> entries;
  std::vector<uint64_t> sorted_pairs;
  std::vector<int> bucket;
  std::vector<uint64_t> pairs;
  size_t max_pairs = 0;          // this query's budget of candidate pairs
  bool overflow = false;         // the budget ran out
  std::vector<ContactPoint> pts;
  std::vector<int> tris, stack;
  collision::Scratch scratch;

  explicit Impl(const Model& m) : model(m) {
    ignore.resize(m.bodies.size());
    std::map<const TriMesh*, int> hull_cache;  // lookup only, never iterated
    for (size_t b = 0; b < m.bodies.size(); ++b) {
      int child_counter = 0;
      AddShape(static_cast<int>(b), m.bodies[b].shape, false, Vec3::Zero(), Mat3::Identity(), -1,
               &child_counter, &hull_cache);
    }
  }

  void AddShape(int body, const Shape& shape, bool has_local, const Vec3& lp, const Mat3& lr,
                int child, int* child_counter, std::map<const TriMesh*, int>* hull_cache) {
    Geom g;
    g.body = body;
    g.child = child;
    g.is_static = model.bodies[body].is_static;
    g.has_local = has_local;
    g.local_p = lp;
    g.local_R = lr;
    switch (shape.kind) {
      case ShapeKind::kSphere:
        g.convex.kind = GeomKind::kSphere;
        g.convex.radius = shape.radius;
        break;
      case ShapeKind::kBox:
        g.convex.kind = GeomKind::kBox;
        g.convex.half = 0.5 * shape.size;
        break;
      case ShapeKind::kCapsule:
        g.convex.kind = GeomKind::kCapsule;
        g.convex.radius = shape.radius;
        g.convex.half_length = 0.5 * shape.length;
        break;
      case ShapeKind::kCylinder:
        g.convex.kind = GeomKind::kCylinder;
        g.convex.radius = shape.radius;
        g.convex.half_length = 0.5 * shape.length;
        break;
      case ShapeKind::kPlane: {
        g.type = GeomType::kPlane;
        g.is_static = true;
        const double len = shape.normal.norm();
        if (!(len > 0)) return;
        g.plane_n = shape.normal / len;
        g.plane_d = shape.offset / len;
        planes.push_back(static_cast<int>(geoms.size()));
        geoms.push_back(g);
        return;
      }
      case ShapeKind::kMesh: {
        if (shape.mesh.collision == MeshRef::Collision::kMesh) {
          if (!shape.mesh.triangles || shape.mesh.triangles->triangles.empty()) return;
          auto md = std::make_unique<MeshData>();
          md->Build(shape.mesh.triangles);
          if (md->nodes.empty()) return;
          g.type = GeomType::kMesh;
          g.mesh = static_cast<int>(meshes.size());
          meshes.push_back(std::move(md));
          geoms.push_back(g);
          return;
        }
        const TriMesh* src = shape.mesh.hull ? shape.mesh.hull.get() : nullptr;
        if (src == nullptr) return;
        int hi_index;
        auto it = hull_cache->find(src);
        if (it != hull_cache->end()) {
          hi_index = it->second;
        } else {
          auto h = std::make_unique<HullData>();
          if (!collision::BuildHull(*src, h.get())) return;
          hi_index = static_cast<int>(hulls.size());
          hulls.push_back(std::move(h));
          (*hull_cache)[src] = hi_index;
        }
        g.convex.kind = GeomKind::kHull;
        g.convex.hull = hulls[hi_index].get();
        break;
      }
      case ShapeKind::kCompound:
        for (const ShapeChild& c : shape.children) {
          const Mat3 cr = c.rotation.normalized().toRotationMatrix();
          const int index = child < 0 ? (*child_counter)++ : child;
          AddShape(body, c.shape, true, lp + lr * c.position, lr * cr, index, child_counter,
                   hull_cache);
        }
        return;
    }
    fcl.push_back(collision::MakeFclGeom(g.convex));
    g.convex.fcl = fcl.back().get();
    geoms.push_back(g);
  }

  bool Ignored(int a, int b) const {
    if (a > b) std::swap(a, b);
    const std::vector<int>& v = ignore[a];
    return !v.empty() && std::binary_search(v.begin(), v.end(), b);
  }

  Placed PlacedOf(int i) const {
    Placed p;
    p.g = &geoms[i].convex;
    p.kind = geoms[i].convex.kind;
    p.p = wp[i];
    p.R = wr[i];
    return p;
  }

  // The radius of curvature of geom g's surface at any contact: its whole surface is that
  // far from a material centre (a point for spheres, the axis segment for capsules); 0 for
  // flat faces, edges, corners and the other shapes.
  double RoundRadius(int g) const {
    if (geoms[g].type != GeomType::kConvex) return 0;
    const ConvexGeom& c = geoms[g].convex;
    return c.kind == GeomKind::kSphere || c.kind == GeomKind::kCapsule ? c.radius : 0;
  }

  void Emit(int ga, int gb, std::vector<Contact>* out) {
    // pts hold contacts of geom ga (first) vs gb: reversed when needed so that a < b.
    const int ba = geoms[ga].body, bb = geoms[gb].body;
    const bool flip = ba > bb;
    const double round_ga = RoundRadius(ga), round_gb = RoundRadius(gb);
    for (const ContactPoint& c : pts) {
      Contact k;
      if (!flip) {
        k.body_a = ba;
        k.body_b = bb;
        k.normal = c.normal;
        k.point_a = c.pa;
        k.point_b = c.pb;
        k.round_a = round_ga;
        k.round_b = round_gb;
      } else {
        k.body_a = bb;
        k.body_b = ba;
        k.normal = -c.normal;
        k.point_a = c.pb;
        k.point_b = c.pa;
        k.round_a = round_gb;
        k.round_b = round_ga;
      }
      k.separation = c.sep;
      out->push_back(k);
    }
  }

  void MeshPair(int gm, int gc, double margin) {
    // Contacts of convex gc (first) vs the triangles of mesh gm, into pts.
    pts.clear();
    const MeshData& md = *meshes[geoms[gm].mesh];
    const Vec3& mp = wp[gm];
    const Mat3& mr = wr[gm];
    const Vec3 c = 0.5 * (lo[gc] + hi[gc]);
    const Vec3 e = 0.5 * (hi[gc] - lo[gc]) + Vec3::Constant(margin);
    const Vec3 lc = mr.transpose() * (c - mp);
    const Vec3 le = mr.transpose().cwiseAbs() * e;
    md.Query(lc - le, lc + le, &tris, &stack);
    const Placed a = PlacedOf(gc);
    for (int t : tris) {
      const auto& tv = md.mesh->triangles[t];
      Placed tp;
      tp.kind = GeomKind::kTriangle;
      for (int k = 0; k < 3; ++k) tp.tri[k] = mp + mr * md.mesh->vertices[tv[k]];
      tp.tri_normal = mr * md.normals[t];
      tp.p = (tp.tri[0] + tp.tri[1] + tp.tri[2]) / 3;
      const size_t before = pts.size();
      collision::CollideConvex(a, tp, margin, &scratch, &pts);
      if (md.active_edges[t] == 0x7) continue;
      const Vec3 w[3] = {tp.tri[0], tp.tri[1], tp.tri[2]};
      size_t keep = before;
      for (size_t k = before; k < pts.size(); ++k) {
        const bool face = -pts[k].normal.dot(tp.tri_normal) > 0.9998;
        if (face || md.ActiveFeature(t, w, pts[k].pb)) pts[keep++] = pts[k];
      }
      pts.resize(keep);
    }
    // The same point from two triangles sharing an edge: keep the first (deepest on ties).
    size_t keep = 0;
    for (size_t k = 0; k < pts.size(); ++k) {
      bool dup = false;
      for (size_t m = 0; m < keep; ++m) {
        if ((pts[m].pa - pts[k].pa).squaredNorm() < 1e-14 &&
            pts[m].normal.dot(pts[k].normal) > 0.9999) {
          if (pts[k].sep < pts[m].sep) pts[m] = pts[k];
          dup = true;
          break;
        }
      }
      if (!dup) pts[keep++] = pts[k];
    }
    pts.resize(keep);
    collision::ReduceManifold(&pts);
  }

  bool Candidate(int i, int j) const {
    // i, j: geometry indices with overlapping boxes.
    const Geom& gi = geoms[i];
    const Geom& gj = geoms[j];
    if (gi.body == gj.body || (gi.is_static && gj.is_static)) return false;
    if (gi.type == GeomType::kMesh && gj.type == GeomType::kMesh) return false;
    return !Ignored(gi.body, gj.body);
  }
  bool Overlap(int i, int j) const {
    return !((lo[j].array() > hi[i].array()).any() || (hi[j].array() < lo[i].array()).any());
  }
  void AddPair(int i, int j) {
    const uint32_t a = static_cast<uint32_t>(std::min(i, j));
    const uint32_t b = static_cast<uint32_t>(std::max(i, j));
    if (pairs.size() >= max_pairs) {
      overflow = true;
      return;
    }
    pairs.push_back(uint64_t{a} << 32 | b);
  }
  static uint64_t CellKey(int x, int y, int z) {
    auto u = [](int v) { return static_cast<uint64_t>(static_cast<uint32_t>(v)) & 0x1fffff; };
    return (u(x) << 42) | (u(y) << 21) | u(z);
  }

  // Broadphase: a uniform hash grid with cells twice the median box size. Each pair is
  // reported from the one cell holding the low corner of the two boxes' overlap; boxes
  // spanning more than 64 cells are tested against everything. The pair list is sorted
  // afterwards, so the hash layout never shows in the output.
  void GridPairs() {
    const size_t n = items.size();
    if (n < 2) return;
    extents.resize(n);
    for (size_t k = 0; k < n; ++k) extents[k] = (hi[items[k]] - lo[items[k]]).maxCoeff();
    std::nth_element(extents.begin(), extents.begin() + static_cast<std::ptrdiff_t>(n / 2),
                     extents.end());
    double cell = 2 * extents[n / 2];
    if (!(cell > 1e-6)) cell = 1;
    const double inv = 1 / cell;
    cells.resize(n);
    large.clear();
    size_t total = 0;
    for (size_t k = 0; k < n; ++k) {
      const int g = items[k];
      Cells& c = cells[k];
      double count = 1;
      for (int a = 0; a < 3; ++a) {
        // A non-finite bound (a body that blew up; the world's guard stops it) spans all
        // cells, so it goes to the large list instead of a cast of NaN to int.
        const double fl = std::floor(lo[g][a] * inv), fh = std::floor(hi[g][a] * inv);
        const double l = std::isfinite(fl) ? std::clamp(fl, -1e6, 1e6) : -1e6;
        const double h = std::isfinite(fh) ? std::clamp(fh, -1e6, 1e6) : 1e6;
        c.lo[a] = static_cast<int>(l);
        c.hi[a] = static_cast<int>(h);
        count *= h - l + 1;
      }
      if (count > 64) {
        large.push_back(static_cast<int>(k));
        c.hi[0] = c.lo[0] - 1;  // no cells
      } else {
        total += static_cast<size_t>(count);
      }
    }
    size_t cap = 16;
    while (cap < 2 * total) cap *= 2;
    const int shift = 64 - std::countr_zero(cap);
    table.assign(cap, {~uint64_t{0}, -1});
    entries.clear();
    auto slot_of = [&](uint64_t key) -> Slot& {
      size_t h = static_cast<size_t>((key * 0x9E3779B97F4A7C15ull) >> shift);
      while (table[h].key != key && table[h].head >= 0) h = (h + 1) & (cap - 1);
      return table[h];
    };
    for (size_t k = 0; k < n; ++k) {
      const Cells& c = cells[k];
      for (int x = c.lo[0]; x <= c.hi[0]; ++x) {
        for (int y = c.lo[1]; y <= c.hi[1]; ++y) {
          for (int z = c.lo[2]; z <= c.hi[2]; ++z) {
            const uint64_t key = CellKey(x, y, z);
            Slot& sl = slot_of(key);
            sl.key = key;
            entries.push_back({static_cast<int>(k), sl.head});
            sl.head = static_cast<int>(entries.size()) - 1;
          }
        }
      }
    }
    for (size_t k = 0; k < n && !overflow; ++k) {
      const Cells& c = cells[k];
      const int i = items[k];
      for (int x = c.lo[0]; x <= c.hi[0]; ++x) {
        for (int y = c.lo[1]; y <= c.hi[1]; ++y) {
          for (int z = c.lo[2]; z <= c.hi[2]; ++z) {
            for (int e = slot_of(CellKey(x, y, z)).head; e >= 0; e = entries[e].next) {
              const int kj = entries[e].item;
              if (kj <= static_cast<int>(k)) continue;
              const Cells& d = cells[kj];
              if (std::max(c.lo[0], d.lo[0]) != x || std::max(c.lo[1], d.lo[1]) != y ||
                  std::max(c.lo[2], d.lo[2]) != z) {
                continue;
              }
              const int j = items[kj];
              if (Overlap(i, j) && Candidate(i, j)) AddPair(i, j);
            }
          }
        }
      }
    }
    for (size_t l = 0; l < large.size() && !overflow; ++l) {
      const int kl = large[l];
      const int i = items[kl];
      for (size_t k = 0; k < n; ++k) {
        const bool other_large = cells[k].hi[0] < cells[k].lo[0];
        if (static_cast<int>(k) == kl || (other_large && static_cast<int>(k) < kl)) continue;
        const int j = items[k];
        if (Overlap(i, j) && Candidate(i, j)) AddPair(i, j);
      }
    }
  }

  // Sorts `pairs` by (first, second): a counting sort on the first index, then the few
  // pairs of each first index by the second.
  void SortPairs() {
    const size_t ng = geoms.size();
    bucket.assign(ng + 1, 0);
    for (uint64_t p : pairs) ++bucket[(p >> 32) + 1];
    for (size_t i = 0; i < ng; ++i) bucket[i + 1] += bucket[i];
    sorted_pairs.resize(pairs.size());
    for (uint64_t p : pairs) sorted_pairs[bucket[p >> 32]++] = p;
    // bucket[i] is now the end of first index i.
    size_t begin = 0;
    for (size_t i = 0; i < ng; ++i) {
      const size_t end = bucket[i];
      if (end - begin > 1) {
        std::sort(sorted_pairs.begin() + static_cast<std::ptrdiff_t>(begin),
                  sorted_pairs.begin() + static_cast<std::ptrdiff_t>(end));
      }
      begin = end;
    }
    pairs.swap(sorted_pairs);
  }

  std::string Find(const std::vector<CollisionPose>& poses, const ContactQuery& query,
                   std::vector<Contact>* out) {
    const size_t nb = model.bodies.size();
    if (poses.size() != nb) throw std::invalid_argument("FindContacts: one pose per body");
    if (!query.margins.empty() && query.margins.size() != nb) {
      throw std::invalid_argument("FindContacts: margins must be empty or one per body");
    }
    if (!query.active.empty() && query.active.size() != nb) {
      throw std::invalid_argument("FindContacts: active must be empty or one per body");
    }
    auto margin_of = [&](int b) { return query.margins.empty() ? 0.0 : query.margins[b]; };
    auto active = [&](int b) { return query.active.empty() || query.active[b] != 0; };
    const size_t ng = geoms.size();
    wp.resize(ng);
    wr.resize(ng);
    on.resize(ng);
    lo.resize(ng);
    hi.resize(ng);
    items.clear();
    int last_body = -1;
    Mat3 body_R = Mat3::Identity();
    for (size_t i = 0; i < ng; ++i) {
      const Geom& g = geoms[i];
      on[i] = active(g.body) ? 1 : 0;
      if (!on[i] || g.type == GeomType::kPlane) continue;
      const CollisionPose& pose = poses[g.body];
      if (g.body != last_body) {
        body_R = pose.rotation.normalized().toRotationMatrix();
        last_body = g.body;
      }
      if (g.has_local) {
        wp[i] = pose.position + body_R * g.local_p;
        wr[i] = body_R * g.local_R;
      } else {
        wp[i] = pose.position;
        wr[i] = body_R;
      }
      if (g.type == GeomType::kMesh) {
        const MeshData& md = *meshes[g.mesh];
        const Vec3 c = 0.5 * (md.Lo() + md.Hi()), e = 0.5 * (md.Hi() - md.Lo());
        const Vec3 wc = wp[i] + wr[i] * c, we = wr[i].cwiseAbs() * e;
        lo[i] = wc - we;
        hi[i] = wc + we;
      } else {
        collision::ConvexAabb(PlacedOf(static_cast<int>(i)), &lo[i], &hi[i]);
      }
      const double m = margin_of(g.body);
      lo[i].array() -= m;
      hi[i].array() += m;
      items.push_back(static_cast<int>(i));
    }
    pairs.clear();
    overflow = false;
    max_pairs = std::numeric_limits<size_t>::max();
    if (query.pairs_per_shape > 0) {
      max_pairs = query.pairs_per_shape * (items.size() + planes.size()) + 4096;
    }
    GridPairs();
    // Planes against every active dynamic convex geometry.
    for (int p : planes) {
      if (!on[p]) continue;
      const Geom& gp = geoms[p];
      const double mp = margin_of(gp.body);
      for (size_t i = 0; i < ng; ++i) {
        const Geom& g = geoms[i];
        if (!on[i] || g.type != GeomType::kConvex || g.is_static || g.body == gp.body) continue;
        const Vec3 c = 0.5 * (lo[i] + hi[i]), e = 0.5 * (hi[i] - lo[i]);
        const double lowest = gp.plane_n.dot(c) - gp.plane_n.cwiseAbs().dot(e);
        if (lowest > gp.plane_d + mp) continue;
        if (Ignored(gp.body, g.body)) continue;
        AddPair(static_cast<int>(i), p);
      }
    }
    if (overflow) {
      // Bodies piled inside each other (all placed at one point, say): every pair of them is
      // a candidate and the work grows with their square. Refused before it is done.
      const Geom& ga = geoms[pairs.front() >> 32];
      const Geom& gb = geoms[pairs.front() & 0xffffffffu];
      const std::string a = model.bodies[static_cast<size_t>(ga.body)].name;
      const std::string b = model.bodies[static_cast<size_t>(gb.body)].name;
      pairs.clear();
      return "more than " + std::to_string(max_pairs) + " pairs of shapes touching or near each "
             "other (the limit is " + std::to_string(query.pairs_per_shape) + " per shape, "
             "plus 4096): are bodies placed inside each other? ('" + a + "' and '" + b +
             "' are one such pair)";
    }
    // Geometry order is (body, child) order: sorting the pairs sorts the contacts.
    SortPairs();

    for (const uint64_t key : pairs) {
      const int i = static_cast<int>(key >> 32), j = static_cast<int>(key & 0xffffffffu);
      const Geom& gi = geoms[i];
      const Geom& gj = geoms[j];
      const double margin = margin_of(gi.body) + margin_of(gj.body);
      pts.clear();
      if (gi.type == GeomType::kPlane || gj.type == GeomType::kPlane) {
        const int c = gi.type == GeomType::kPlane ? j : i;
        const Geom& gp = gi.type == GeomType::kPlane ? gi : gj;
        collision::CollidePlane(PlacedOf(c), gp.plane_n, gp.plane_d, margin, &pts);
        Emit(c, c == i ? j : i, out);
        continue;
      }
      if (gi.type == GeomType::kMesh || gj.type == GeomType::kMesh) {
        const int m = gi.type == GeomType::kMesh ? i : j;
        const int c = m == i ? j : i;
        MeshPair(m, c, margin);
        Emit(c, m, out);
        continue;
      }
      collision::CollideConvex(PlacedOf(i), PlacedOf(j), margin, &scratch, &pts);
      Emit(i, j, out);
    }
    return "";
  }
};

CollisionWorld::CollisionWorld(const Model& model) : impl_(std::make_unique<Impl>(model)) {}
CollisionWorld::~CollisionWorld() = default;

void CollisionWorld::IgnorePair(int a, int b) {
  if (a == b) return;
  if (a > b) std::swap(a, b);
  std::vector<int>& v = impl_->ignore.at(a);
  auto it = std::lower_bound(v.begin(), v.end(), b);
  if (it == v.end() || *it != b) v.insert(it, b);
}

std::string CollisionWorld::FindContacts(const std::vector<CollisionPose>& poses,
                                         const ContactQuery& query, std::vector<Contact>* out) {
  return impl_->Find(poses, query, out);
}

}  // namespace guidesim
