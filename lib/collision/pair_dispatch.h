#pragma once
// Internal to lib/collision: the collision geometries of a CollisionWorld and the table that
// gives, for each pair of geometry types (convex x convex, convex x plane, convex x mesh,
// ...), the routine that computes their contact points. The convex routines themselves are
// in narrowphase.cpp (its own table by shape kind); the mesh routine queries the mesh's BVH.
#include <memory>
#include <vector>

#include "collision/mesh_bvh.h"
#include "collision/narrowphase.h"
#include "math/types.h"

namespace guidesim::collision {

enum class GeomType { kConvex, kPlane, kMesh };
inline constexpr int kGeomTypeCount = 3;

// One collision geometry: a body's shape, or one child of a compound.
struct Geom {
  GeomType type = GeomType::kConvex;
  int body = -1;
  int child = -1;  // compound child index, -1 for the body's own shape
  bool is_static = false;
  bool has_local = false;  // bodyFromGeom is not the identity
  Vec3 local_p{0, 0, 0};
  Mat3 local_R = Mat3::Identity();
  ConvexGeom convex;      // kConvex
  Vec3 plane_n{0, 1, 0};  // kPlane: the solid half-space plane_n . x <= plane_d
  double plane_d = 0;
  int mesh = -1;  // kMesh: index of its MeshBvh
};

// What a pair routine reads of one query: the geometries, their world placement and boxes
// (margins included), and scratch space.
struct PairContext {
  const std::vector<Geom>& geoms;
  const std::vector<std::unique_ptr<MeshBvh>>& meshes;
  const std::vector<Vec3>& wp;  // per geometry: world position of its frame
  const std::vector<Mat3>& wr;  // per geometry: world rotation of its frame
  const std::vector<Vec3>& lo;  // per geometry: world box (with the body's margin)
  const std::vector<Vec3>& hi;
  Scratch* scratch;
  std::vector<int>* tris;   // candidate triangles
  std::vector<int>* stack;  // BVH traversal

  Placed PlacedOf(int i) const {
    Placed p;
    p.g = &geoms[i].convex;
    p.kind = geoms[i].convex.kind;
    p.p = wp[i];
    p.R = wr[i];
    return p;
  }
};

// The contacts of the candidate pair of geometries (i, j), at most `margin` apart, appended
// to *pts (which is empty on entry), each from the surface of the geometry returned (its
// `pa`) to the other one's. The caller turns them into Contacts between the bodies.
using PairFn = int (*)(const PairContext& ctx, int i, int j, double margin,
                       std::vector<ContactPoint>* pts);

// The routine for a pair of geometry types (either order).
PairFn PairRoutine(GeomType a, GeomType b);

}  // namespace guidesim::collision
