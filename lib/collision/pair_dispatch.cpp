#include "collision/pair_dispatch.h"

namespace guidesim::collision {
namespace {

// Two convex shapes: the narrowphase of narrowphase.cpp, from i to j.
int ConvexConvex(const PairContext& ctx, int i, int j, double margin,
                 std::vector<ContactPoint>* pts) {
  CollideConvex(ctx.PlacedOf(i), ctx.PlacedOf(j), margin, ctx.scratch, pts);
  return i;
}

// A convex shape c and a plane p (analytic), from c to the plane.
int ConvexPlane(const PairContext& ctx, int c, int p, double margin,
                std::vector<ContactPoint>* pts) {
  const Geom& gp = ctx.geoms[p];
  CollidePlane(ctx.PlacedOf(c), gp.plane_n, gp.plane_d, margin, pts);
  return c;
}
int PlaneConvex(const PairContext& ctx, int p, int c, double margin,
                std::vector<ContactPoint>* pts) {
  return ConvexPlane(ctx, c, p, margin, pts);
}

// A convex shape gc and the triangles of static mesh gm near it (found with the mesh's BVH),
// from gc to the mesh: the convex narrowphase per triangle, contacts on inactive edges
// dropped, the same point from two triangles merged, then reduced to a manifold.
int ConvexMesh(const PairContext& ctx, int gc, int gm, double margin,
               std::vector<ContactPoint>* pts) {
  const MeshBvh& md = *ctx.meshes[ctx.geoms[gm].mesh];
  const Vec3& mp = ctx.wp[gm];
  const Mat3& mr = ctx.wr[gm];
  const Vec3 c = 0.5 * (ctx.lo[gc] + ctx.hi[gc]);
  const Vec3 e = 0.5 * (ctx.hi[gc] - ctx.lo[gc]) + Vec3::Constant(margin);
  const Vec3 lc = mr.transpose() * (c - mp);
  const Vec3 le = mr.transpose().cwiseAbs() * e;
  md.Query(lc - le, lc + le, ctx.tris, ctx.stack);
  const Placed a = ctx.PlacedOf(gc);
  for (int t : *ctx.tris) {
    const auto& tv = md.mesh().triangles[t];
    Placed tp;
    tp.kind = GeomKind::kTriangle;
    for (int k = 0; k < 3; ++k) tp.tri[k] = mp + mr * md.mesh().vertices[tv[k]];
    tp.tri_normal = mr * md.normal(t);
    tp.p = (tp.tri[0] + tp.tri[1] + tp.tri[2]) / 3;
    const size_t before = pts->size();
    CollideConvex(a, tp, margin, ctx.scratch, pts);
    if (md.active_edges(t) == 0x7) continue;
    const Vec3 w[3] = {tp.tri[0], tp.tri[1], tp.tri[2]};
    size_t keep = before;
    for (size_t k = before; k < pts->size(); ++k) {
      const bool face = -(*pts)[k].normal.dot(tp.tri_normal) > 0.9998;
      if (face || md.ActiveFeature(t, w, (*pts)[k].pb)) (*pts)[keep++] = (*pts)[k];
    }
    pts->resize(keep);
  }
  // The same point from two triangles sharing an edge: keep the first (deepest on ties).
  size_t keep = 0;
  for (size_t k = 0; k < pts->size(); ++k) {
    bool dup = false;
    for (size_t m = 0; m < keep; ++m) {
      if (((*pts)[m].pa - (*pts)[k].pa).squaredNorm() < 1e-14 &&
          (*pts)[m].normal.dot((*pts)[k].normal) > 0.9999) {
        if ((*pts)[k].sep < (*pts)[m].sep) (*pts)[m] = (*pts)[k];
        dup = true;
        break;
      }
    }
    if (!dup) (*pts)[keep++] = (*pts)[k];
  }
  pts->resize(keep);
  ReduceManifold(pts);
  return gc;
}
int MeshConvex(const PairContext& ctx, int gm, int gc, double margin,
               std::vector<ContactPoint>* pts) {
  return ConvexMesh(ctx, gc, gm, margin, pts);
}

// Pairs that are never candidates (planes and meshes are static, and static pairs are
// skipped; mesh-mesh is not supported): no contacts.
int NoContacts(const PairContext&, int i, int, double, std::vector<ContactPoint>*) { return i; }

// Indexed by [GeomType of i][GeomType of j].
constexpr PairFn kPairTable[kGeomTypeCount][kGeomTypeCount] = {
    /* kConvex */ {ConvexConvex, ConvexPlane, ConvexMesh},
    /* kPlane  */ {PlaneConvex, NoContacts, NoContacts},
    /* kMesh   */ {MeshConvex, NoContacts, NoContacts},
};

}  // namespace

PairFn PairRoutine(GeomType a, GeomType b) {
  return kPairTable[static_cast<int>(a)][static_cast<int>(b)];
}

}  // namespace guidesim::collision
