#pragma once
// Collision detection behind guidesim's own types, all computed here: the broadphase is a
// uniform hash grid over the shapes' world boxes (broadphase.h); static triangle meshes
// (`collision: mesh`) give their candidate triangles through an AABB tree of their own
// (mesh_bvh.h); a table by the pair's shape types picks the contact routine (pair_dispatch.h).
// The narrowphase (narrowphase.cpp) is analytic or SAT-based with clipped manifolds for most
// pairs of shapes (planes, spheres, capsules, boxes, hulls, mesh triangles); FCL (0.7:
// GJK/EPA through libccd, fcl_bridge.cpp) only gives the closest points or deepest
// penetration where it has no routine (a capsule or a cylinder against a box, a hull or
// another cylinder; a cylinder against a triangle), where SAT would be too slow (big hulls),
// and where clipping leaves no point. FCL types never leave lib/collision.
#include <array>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/status.h"
#include "math/types.h"
#include "scene/model.h"

namespace guidesim {

// worldFromBody of a body's frame origin (not its centre of mass).
struct CollisionPose {
  Vec3 position{0, 0, 0};
  Quat rotation = Quat::Identity();
};

// One contact point between bodies a and b (a < b in Model::bodies order).
struct Contact {
  int body_a = -1;
  int body_b = -1;
  Vec3 normal{0, 1, 0};          // world, unit, pointing from a towards b
  Vec3 point_a{0, 0, 0};         // world point on a's surface (unit: m)
  Vec3 point_b{0, 0, 0};         // world point on b's surface (unit: m)
  // (point_b - point_a) . normal: negative when the bodies overlap by that depth, positive
  // (up to the margin) for a speculative contact between bodies still apart (unit: m).
  double separation = 0;
  // Radius of curvature of each surface at the point (spheres, capsules; else 0): the point
  // stays at this distance from a material centre, point_a - round_a n (point_b + round_b n),
  // as the body rolls, which keeps a rolling ball from sinking within a timestep (unit: m).
  double round_a = 0;
  double round_b = 0;
};

// Options for one query.
struct ContactQuery {
  // Per body: contacts are also reported between bodies closer than margin_a + margin_b
  // (speculative contacts, which keep fast bodies from tunnelling). Empty: all 0.
  std::vector<double> margins;
  // Per body: false leaves it out entirely (not spawned yet). Empty: all active.
  std::vector<char> active;
  // The budget of candidate pairs (shapes whose boxes overlap) is this many per active shape
  // (every plane counts, active or not), plus 4096; 0: no limit. Real piles have about 10 per shape; bodies placed inside each
  // other have up to one per other shape, and the work grows with the square of their count.
  size_t pairs_per_shape = 0;
  // Pairs (a < b) that collide although IgnorePair named them: bodies whose joint a script
  // broke (sim/world.h). Usually empty.
  std::vector<std::array<int, 2>> restored;
};

// A piece of a rigid body's surface placed in the world, for contact models that integrate
// over the surface itself (the implicit deformable bodies, deform/contact.h). Flat faces
// (boxes, hulls, static mesh triangles) are convex polygons; spheres, capsules and cylinders
// stay curved; planes are planes.
struct SurfacePiece {
  enum class Kind { kPlane, kPolygon, kSphere, kCapsule, kCylinder };
  Kind kind = Kind::kPlane;
  // kPlane, kPolygon: the unit outward normal and the offset (normal . x = offset on the
  // surface; the solid side is normal . x < offset).
  Vec3 normal{0, 1, 0};
  double offset = 0;
  // kPolygon: the face's corners, convex, counter-clockwise seen from outside (world, m).
  std::vector<Vec3> polygon;
  // kSphere, kCapsule, kCylinder: the centre, and worldFromPiece whose local Y is the axis.
  Vec3 centre{0, 0, 0};
  Mat3 rotation = Mat3::Identity();
  double radius = 0;             // (unit: m)
  double half_length = 0;        // capsule: half its segment; cylinder: half its height (m)
};

class CollisionWorld {
 public:
  // Builds the collision geometry of every body of `model` (which must outlive this).
  explicit CollisionWorld(const Model& model);
  ~CollisionWorld();
  CollisionWorld(const CollisionWorld&) = delete;
  CollisionWorld& operator=(const CollisionWorld&) = delete;

  // Pairs (a < b) that never collide, e.g. bodies joined by a joint.
  void IgnorePair(int a, int b);

  // All contacts at `poses` (one per body), appended to *out in a deterministic order:
  // sorted by (body_a, body_b), then in a fixed order within a pair. Up to 4 points per
  // convex pair (a manifold enough for resting contact: a box on a plane or a box gives 4),
  // and per child for compounds; static-static pairs are skipped. An error, with no contacts
  // added, when the query's pair budget runs out (the message names the limit and a pair),
  // or when `poses`, `query.margins` or `query.active` do not have one entry per body.
  Status FindContacts(const std::vector<CollisionPose>& poses, const ContactQuery& query,
                      std::vector<Contact>* out);

  // The surface of body `body` at `pose` near the world box [lo, hi]: every piece of it whose
  // bounds overlap the box (static mesh triangles through their tree; every face of a box or
  // a hull whose plane passes the box), replacing *out, in a fixed order.
  void SurfaceNear(int body, const CollisionPose& pose, const Vec3& lo, const Vec3& hi,
                   std::vector<SurfacePiece>* out);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace guidesim
