// CollisionWorld: the geometry of every body, built once, and the query. A query places the
// geometries, finds the candidate pairs (broadphase.h), and runs the routine of each pair's
// geometry types (pair_dispatch.h): the convex narrowphase of narrowphase.cpp, analytic
// planes, and static triangle meshes through their own BVH (mesh_bvh.h).
#include "collision/collision.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <string>

#include "collision/broadphase.h"
#include "collision/mesh_bvh.h"
#include "collision/narrowphase.h"
#include "collision/pair_dispatch.h"

namespace guidesim {

using collision::Broadphase;
using collision::ContactPoint;
using collision::ConvexGeom;
using collision::Geom;
using collision::GeomKind;
using collision::GeomType;
using collision::HullData;
using collision::MeshBvh;
using collision::PairContext;

struct CollisionWorld::Impl {
  const Model& model;
  std::vector<Geom> geoms;  // in (body, child) order
  std::vector<std::unique_ptr<HullData>> hulls;
  std::vector<collision::FclGeomPtr> fcl;
  std::vector<std::unique_ptr<MeshBvh>> meshes;
  std::vector<int> planes;  // geom indices
  std::vector<std::vector<int>> ignore;  // per body a, sorted bodies b > a

  // Per-query buffers, reused.
  std::vector<Vec3> wp;
  std::vector<Mat3> wr;
  std::vector<char> on;
  std::vector<Vec3> lo, hi;
  std::vector<int> items;  // geometries in the broadphase this call, ascending
  Broadphase broadphase;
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
          auto md = std::make_unique<MeshBvh>();
          md->Build(shape.mesh.triangles);
          if (md->empty()) return;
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
    if (v.empty() || !std::binary_search(v.begin(), v.end(), b)) return false;
    for (const std::array<int, 2>& r : *restored) {
      if (r[0] == a && r[1] == b) return false;
    }
    return true;
  }
  // The query's restored pairs, during Find.
  const std::vector<std::array<int, 2>>* restored = &kNoPairs;
  static inline const std::vector<std::array<int, 2>> kNoPairs;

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

  // Whether geometries i and j (boxes overlapping) may collide.
  bool Candidate(int i, int j) const {
    const Geom& gi = geoms[i];
    const Geom& gj = geoms[j];
    if (gi.body == gj.body || (gi.is_static && gj.is_static)) return false;
    if (gi.type == GeomType::kMesh && gj.type == GeomType::kMesh) return false;
    return !Ignored(gi.body, gj.body);
  }

  Status Find(const std::vector<CollisionPose>& poses, const ContactQuery& query,
              std::vector<Contact>* out) {
    const size_t nb = model.bodies.size();
    if (poses.size() != nb) return Status::Error("FindContacts: one pose per body");
    restored = &query.restored;
    if (!query.margins.empty() && query.margins.size() != nb) {
      return Status::Error("FindContacts: margins must be empty or one per body");
    }
    if (!query.active.empty() && query.active.size() != nb) {
      return Status::Error("FindContacts: active must be empty or one per body");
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
    const PairContext ctx{geoms, meshes, wp, wr, lo, hi, &scratch, &tris, &stack};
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
        const MeshBvh& md = *meshes[g.mesh];
        const Vec3 c = 0.5 * (md.Lo() + md.Hi()), e = 0.5 * (md.Hi() - md.Lo());
        const Vec3 wc = wp[i] + wr[i] * c, we = wr[i].cwiseAbs() * e;
        lo[i] = wc - we;
        hi[i] = wc + we;
      } else {
        collision::ConvexAabb(ctx.PlacedOf(static_cast<int>(i)), &lo[i], &hi[i]);
      }
      const double m = margin_of(g.body);
      lo[i].array() -= m;
      hi[i].array() += m;
      items.push_back(static_cast<int>(i));
    }
    size_t max_pairs = std::numeric_limits<size_t>::max();
    if (query.pairs_per_shape > 0) {
      max_pairs = query.pairs_per_shape * (items.size() + planes.size()) + 4096;
    }
    broadphase.Reset(max_pairs);
    broadphase.GridPairs(items, lo, hi, [this](int i, int j) { return Candidate(i, j); });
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
        broadphase.AddPair(static_cast<int>(i), p);
      }
    }
    if (broadphase.overflow()) {
      // Bodies piled inside each other (all placed at one point, say): every pair of them is
      // a candidate and the work grows with their square. Refused before it is done.
      const uint64_t first = broadphase.pairs().front();
      const Geom& ga = geoms[static_cast<size_t>(Broadphase::First(first))];
      const Geom& gb = geoms[static_cast<size_t>(Broadphase::Second(first))];
      const std::string a = model.bodies[static_cast<size_t>(ga.body)].name;
      const std::string b = model.bodies[static_cast<size_t>(gb.body)].name;
      broadphase.ClearPairs();
      return Status::Error("more than " + std::to_string(max_pairs) +
                           " pairs of shapes touching or near each "
                           "other (the limit is " +
                           std::to_string(query.pairs_per_shape) +
                           " per shape, "
                           "plus 4096): are bodies placed inside each other? ('" +
                           a + "' and '" + b + "' are one such pair)");
    }
    // Geometry order is (body, child) order: sorting the pairs sorts the contacts.
    broadphase.SortPairs(ng);

    for (const uint64_t key : broadphase.pairs()) {
      const int i = Broadphase::First(key), j = Broadphase::Second(key);
      const Geom& gi = geoms[i];
      const Geom& gj = geoms[j];
      const double margin = margin_of(gi.body) + margin_of(gj.body);
      pts.clear();
      const int first = collision::PairRoutine(gi.type, gj.type)(ctx, i, j, margin, &pts);
      Emit(first, first == i ? j : i, out);
    }
    return OkStatus();
  }
};


namespace {

// A flat face as a SurfacePiece: its corners (world, CCW seen from outside) and their plane.
void AddPolygon(const Vec3* corners, int count, const Vec3& normal, std::vector<SurfacePiece>* out) {
  SurfacePiece& piece = out->emplace_back();
  piece.kind = SurfacePiece::Kind::kPolygon;
  piece.normal = normal;
  piece.offset = normal.dot(corners[0]);
  piece.polygon.assign(corners, corners + count);
}

// Whether the plane n.x = d crosses the box [lo, hi].
bool PlaneCrossesBox(const Vec3& n, double d, const Vec3& lo, const Vec3& hi) {
  const Vec3 c = 0.5 * (lo + hi), e = 0.5 * (hi - lo);
  return std::abs(n.dot(c) - d) <= n.cwiseAbs().dot(e);
}

}  // namespace

void CollisionWorld::SurfaceNear(int body, const CollisionPose& pose, const Vec3& lo,
                                 const Vec3& hi, std::vector<SurfacePiece>* out) {
  out->clear();
  Impl& m = *impl_;
  const Mat3 body_R = pose.rotation.normalized().toRotationMatrix();
  for (const collision::Geom& g : m.geoms) {
    if (g.body != body) continue;
    if (g.type == GeomType::kPlane) {
      if (!PlaneCrossesBox(g.plane_n, g.plane_d, lo, hi) &&
          g.plane_n.dot(0.5 * (lo + hi)) > g.plane_d) {
        continue;  // the box is wholly outside the half-space
      }
      SurfacePiece& piece = out->emplace_back();
      piece.kind = SurfacePiece::Kind::kPlane;
      piece.normal = g.plane_n;
      piece.offset = g.plane_d;
      continue;
    }
    const Vec3 p = g.has_local ? Vec3(pose.position + body_R * g.local_p) : pose.position;
    const Mat3 R = g.has_local ? Mat3(body_R * g.local_R) : body_R;
    if (g.type == GeomType::kMesh) {
      const MeshBvh& bvh = *m.meshes[static_cast<size_t>(g.mesh)];
      // The query box in the mesh frame: the box of the world box's corners.
      const Vec3 c = R.transpose() * (0.5 * (lo + hi) - p);
      const Vec3 e = R.transpose().cwiseAbs() * (0.5 * (hi - lo));
      m.tris.clear();
      bvh.Query(c - e, c + e, &m.tris, &m.stack);
      const TriMesh& mesh = bvh.mesh();
      for (const int t : m.tris) {
        const std::array<int, 3>& tri = mesh.triangles[static_cast<size_t>(t)];
        const Vec3 corners[3] = {p + R * mesh.vertices[static_cast<size_t>(tri[0])],
                                 p + R * mesh.vertices[static_cast<size_t>(tri[1])],
                                 p + R * mesh.vertices[static_cast<size_t>(tri[2])]};
        const Vec3 n = (corners[1] - corners[0]).cross(corners[2] - corners[0]);
        const double len = n.norm();
        if (!(len > 0)) continue;
        AddPolygon(corners, 3, n / len, out);
      }
      continue;
    }
    const collision::ConvexGeom& cg = g.convex;
    switch (cg.kind) {
      case GeomKind::kSphere:
      case GeomKind::kCapsule:
      case GeomKind::kCylinder: {
        SurfacePiece& piece = out->emplace_back();
        piece.kind = cg.kind == GeomKind::kSphere    ? SurfacePiece::Kind::kSphere
                     : cg.kind == GeomKind::kCapsule ? SurfacePiece::Kind::kCapsule
                                                      : SurfacePiece::Kind::kCylinder;
        piece.centre = p;
        piece.rotation = R;
        piece.radius = cg.radius;
        piece.half_length = cg.half_length;
        break;
      }
      case GeomKind::kBox: {
        // Six faces, each CCW seen from outside: axis i, side s.
        for (int i = 0; i < 3; ++i) {
          const int j = (i + 1) % 3, k = (i + 2) % 3;
          for (const double s : {1.0, -1.0}) {
            const Vec3 n = s * R.col(i);
            const double d = n.dot(p) + cg.half[i];
            if (!PlaneCrossesBox(n, d, lo, hi)) continue;
            const Vec3 fc = p + s * cg.half[i] * R.col(i);
            const Vec3 u = cg.half[j] * R.col(j), v = s * cg.half[k] * R.col(k);
            const Vec3 corners[4] = {fc - u - v, fc + u - v, fc + u + v, fc - u + v};
            AddPolygon(corners, 4, n, out);
          }
        }
        break;
      }
      case GeomKind::kHull: {
        const collision::HullData& h = *cg.hull;
        Vec3 corners[64];
        std::vector<Vec3> many;
        for (const collision::HullData::Face& f : h.faces) {
          const Vec3 n = R * f.normal;
          const double d = f.offset + n.dot(p);
          if (!PlaneCrossesBox(n, d, lo, hi)) continue;
          Vec3* at = corners;
          if (f.count > 64) {
            many.resize(static_cast<size_t>(f.count));
            at = many.data();
          }
          for (int c = 0; c < f.count; ++c) {
            at[c] = p + R * h.vertices[static_cast<size_t>(h.face_verts[static_cast<size_t>(f.first + c)])];
          }
          AddPolygon(at, f.count, n, out);
        }
        break;
      }
      case GeomKind::kTriangle:
        break;  // only placed mesh triangles have this kind
    }
  }
}

CollisionWorld::CollisionWorld(const Model& model) : impl_(std::make_unique<Impl>(model)) {}
CollisionWorld::~CollisionWorld() = default;

void CollisionWorld::IgnorePair(int a, int b) {
  if (a == b) return;
  if (a > b) std::swap(a, b);
  std::vector<int>& v = impl_->ignore.at(a);
  auto it = std::lower_bound(v.begin(), v.end(), b);
  if (it == v.end() || *it != b) v.insert(it, b);
}

Status CollisionWorld::FindContacts(const std::vector<CollisionPose>& poses,
                                    const ContactQuery& query, std::vector<Contact>* out) {
  return impl_->Find(poses, query, out);
}

}  // namespace guidesim
