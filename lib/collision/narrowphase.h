#pragma once
// Internal to lib/collision: convex geometry in a form ready for the narrowphase, the pair
// routines and the manifold builder. Not part of the public API.
#include <array>
#include <memory>
#include <vector>

#include "math/trimesh.h"
#include "math/types.h"

namespace guidesim::collision {

enum class GeomKind { kSphere, kBox, kCapsule, kCylinder, kHull, kTriangle };

// A convex polytope in its own frame, faces merged from coplanar triangles.
struct HullData {
  struct Face {
    Vec3 normal;      // unit, outward
    double offset;    // normal . x for points on the face
    int first;        // into face_verts, a convex CCW loop seen from outside
    int count;
  };
  std::vector<Vec3> vertices;
  std::vector<Face> faces;
  std::vector<int> face_verts;
  std::vector<Vec3> edge_dirs;  // unit, one per set of parallel edges
  Vec3 aabb_min{0, 0, 0}, aabb_max{0, 0, 0};
};

// Builds hull data from a closed convex triangle mesh (e.g. qhull's output). Returns false
// when the mesh has no volume.
bool BuildHull(const TriMesh& mesh, HullData* out);

struct FclGeom;  // FCL geometry (fcl_bridge.cpp), opaque elsewhere

// A convex shape in its geometry frame. Capsules and cylinders run along local Y, boxes
// and hulls are centred at the geometry origin.
struct ConvexGeom {
  GeomKind kind = GeomKind::kSphere;
  double radius = 0;       // sphere, capsule, cylinder
  double half_length = 0;  // capsule (half the distance between cap centres), cylinder
  Vec3 half{0, 0, 0};      // box half extents
  const HullData* hull = nullptr;
  const FclGeom* fcl = nullptr;
};

// A convex shape placed in the world (or a world-space triangle: kind kTriangle, `tri`).
struct Placed {
  const ConvexGeom* g = nullptr;
  GeomKind kind = GeomKind::kSphere;
  Vec3 p{0, 0, 0};
  Mat3 R = Mat3::Identity();
  std::array<Vec3, 3> tri;  // kTriangle: CCW seen from the front
  Vec3 tri_normal{0, 1, 0};  // kTriangle: unit front normal
};

struct ContactPoint {
  Vec3 normal;  // from a to b
  Vec3 pa, pb;  // on a's and b's surface
  double sep;   // (pb - pa) . normal
};

// Scratch buffers reused across pairs (no heap allocation per pair once warmed up).
struct Scratch {
  std::vector<Vec3> fa, fb;        // support features
  std::vector<Vec3> clip0, clip1;  // Sutherland-Hodgman ping-pong
  std::vector<ContactPoint> pts;   // manifold before reduction
  std::vector<Vec3> poly_a, poly_b;  // polytope vertices in world (SAT)
  std::vector<Vec3> nrm_a, nrm_b, edg_a, edg_b;
};

// Contacts between two convex shapes (a before b), normal from a to b, appended to *out
// (at most 4 points). margin: also report pairs apart by up to this distance.
void CollideConvex(const Placed& a, const Placed& b, double margin, Scratch* s,
                   std::vector<ContactPoint>* out);

// Contacts between a convex shape a and the solid half-space n.x <= d (as b): normal from a
// to the plane (that is -n), at most 4 points.
void CollidePlane(const Placed& a, const Vec3& n, double d, double margin,
                  std::vector<ContactPoint>* out);

// Reduces pts to at most 4 points: the deepest, then those spanning the largest area.
void ReduceManifold(std::vector<ContactPoint>* pts);

// World AABB of a placed convex shape.
void ConvexAabb(const Placed& a, Vec3* lo, Vec3* hi);

// FCL narrowphase (fcl_bridge.cpp): the closest points / deepest penetration of two convex
// shapes (GJK/EPA, libccd). Returns false when the shapes are farther apart than margin.
struct FclGeomDeleter {
  void operator()(FclGeom* g) const;
};
using FclGeomPtr = std::unique_ptr<FclGeom, FclGeomDeleter>;
FclGeomPtr MakeFclGeom(const ConvexGeom& g);
bool FclQuery(const Placed& a, const Placed& b, double margin, ContactPoint* out);

}  // namespace guidesim::collision
