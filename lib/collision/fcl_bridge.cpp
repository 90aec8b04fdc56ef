// The only translation unit that includes FCL: geometry for GJK/EPA (libccd) queries
// between convex shapes that have no routine of their own in narrowphase.cpp (capsule or
// cylinder vs polytopes, cylinder vs cylinder or triangle, big polytopes, and the closest
// points when clipping leaves none). Planes never reach FCL; a mesh reaches it only one
// triangle at a time, as a prism (TrianglePrism).
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <memory>

#include "collision/narrowphase.h"

namespace guidesim::collision {

struct FclGeom {
  std::shared_ptr<fcl::CollisionGeometryd> geom;
  bool along_z = false;  // FCL capsule/cylinder: local Z is our local Y
};

void FclGeomDeleter::operator()(FclGeom* g) const { delete g; }

FclGeomPtr MakeFclGeom(const ConvexGeom& g) {
  FclGeomPtr out(new FclGeom);
  switch (g.kind) {
    case GeomKind::kSphere:
      out->geom = std::make_shared<fcl::Sphered>(g.radius);
      break;
    case GeomKind::kBox:
      out->geom = std::make_shared<fcl::Boxd>(2 * g.half.x(), 2 * g.half.y(), 2 * g.half.z());
      break;
    case GeomKind::kCapsule:
      out->geom = std::make_shared<fcl::Capsuled>(g.radius, 2 * g.half_length);
      out->along_z = true;
      break;
    case GeomKind::kCylinder:
      out->geom = std::make_shared<fcl::Cylinderd>(g.radius, 2 * g.half_length);
      out->along_z = true;
      break;
    case GeomKind::kHull: {
      auto verts = std::make_shared<std::vector<fcl::Vector3d>>();
      for (const Vec3& v : g.hull->vertices) verts->push_back(v);
      auto faces = std::make_shared<std::vector<int>>();
      for (const HullData::Face& f : g.hull->faces) {
        faces->push_back(f.count);
        for (int i = 0; i < f.count; ++i) faces->push_back(g.hull->face_verts[f.first + i]);
      }
      out->geom = std::make_shared<fcl::Convexd>(verts, static_cast<int>(g.hull->faces.size()),
                                                 faces);
      break;
    }
    case GeomKind::kTriangle:
      return nullptr;
  }
  out->geom->computeLocalAABB();
  return out;
}

namespace {

fcl::Transform3d ToFcl(const Placed& s) {
  fcl::Transform3d tf = fcl::Transform3d::Identity();
  Mat3 R = s.R;
  if (s.g != nullptr && s.g->fcl != nullptr && s.g->fcl->along_z) {
    // Columns: FCL x -> our x, FCL y -> our -z, FCL z -> our y (a rotation of -90 deg about X).
    Mat3 zy;
    zy << 1, 0, 0, 0, 0, 1, 0, -1, 0;
    R = s.R * zy;
  }
  tf.linear() = R;
  tf.translation() = s.p;
  return tf;
}

}  // namespace

// A triangle as a convex prism reaching `depth` behind its face (FCL has no routine for
// some shapes against TriangleP, e.g. cylinders; and a solid behind suits one-sided meshes).
std::unique_ptr<fcl::Convexd> TrianglePrism(const Placed& t, double depth) {
  auto v = std::make_shared<std::vector<fcl::Vector3d>>();
  for (int i = 0; i < 3; ++i) v->push_back(t.tri[i]);
  for (int i = 0; i < 3; ++i) v->push_back(t.tri[i] - depth * t.tri_normal);
  auto f = std::make_shared<std::vector<int>>(std::vector<int>{
      3, 0, 1, 2, 3, 3, 5, 4, 4, 0, 3, 4, 1, 4, 1, 4, 5, 2, 4, 2, 5, 3, 0});
  return std::make_unique<fcl::Convexd>(v, 5, f);
}

double SizeOf(const Placed& s) {
  if (s.kind == GeomKind::kTriangle || s.g == nullptr) return 0;
  return 2 * (s.g->radius + s.g->half_length + s.g->half.norm());
}

bool FclQuery(const Placed& a, const Placed& b, double margin, ContactPoint* out) {
  // Triangles become FCL prisms in world coordinates.
  std::unique_ptr<fcl::Convexd> tri_a, tri_b;
  const fcl::CollisionGeometryd* ga = nullptr;
  const fcl::CollisionGeometryd* gb = nullptr;
  fcl::Transform3d ta = fcl::Transform3d::Identity(), tb = fcl::Transform3d::Identity();
  if (a.kind == GeomKind::kTriangle) {
    tri_a = TrianglePrism(a, std::max(0.05, SizeOf(b)));
    ga = tri_a.get();
  } else {
    ga = a.g->fcl->geom.get();
    ta = ToFcl(a);
  }
  if (b.kind == GeomKind::kTriangle) {
    tri_b = TrianglePrism(b, std::max(0.05, SizeOf(a)));
    gb = tri_b.get();
  } else {
    gb = b.g->fcl->geom.get();
    tb = ToFcl(b);
  }

  fcl::CollisionRequestd creq(1, true);
  creq.gjk_solver_type = fcl::GST_LIBCCD;
  fcl::CollisionResultd cres;
  fcl::collide(ga, ta, gb, tb, creq, cres);
  if (cres.numContacts() > 0) {
    const fcl::Contactd& c = cres.getContact(0);
    Vec3 n = c.normal;
    const double len = n.norm();
    if (len > 1e-12) {
      n /= len;
      const double depth = c.penetration_depth;
      out->normal = n;
      out->pa = c.pos + 0.5 * depth * n;
      out->pb = c.pos - 0.5 * depth * n;
      out->sep = -depth;
      return true;
    }
  }
  if (margin <= 0) {
    // Touching shapes FCL does not report as colliding: nothing to add.
    return false;
  }
  fcl::DistanceRequestd dreq(true);
  dreq.gjk_solver_type = fcl::GST_LIBCCD;
  fcl::DistanceResultd dres;
  const double d = fcl::distance(ga, ta, gb, tb, dreq, dres);
  if (d > margin || d <= 0) return false;
  const Vec3 pa = dres.nearest_points[0];
  const Vec3 pb = dres.nearest_points[1];
  Vec3 n = pb - pa;
  const double len = n.norm();
  if (len < 1e-12) return false;
  out->normal = n / len;
  out->pa = pa;
  out->pb = pb;
  out->sep = len;
  return true;
}

}  // namespace guidesim::collision
