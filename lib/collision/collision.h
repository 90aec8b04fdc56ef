#pragma once
// Collision detection behind guidesim's own types. FCL (0.7) does the broadphase (dynamic
// AABB tree) and the primitive/convex narrowphase; planes are analytic, and triangle-mesh
// contacts are computed here from candidate triangles found with FCL's BVH (FCL's own plane
// and mesh contacts are wrong on this platform: see docs/physics.md). FCL types never leave
// lib/collision.
#include <memory>
#include <string>
#include <utility>
#include <vector>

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
  // The budget of candidate pairs (shapes whose boxes overlap) is this many per active shape,
  // plus 4096; 0: no limit. Real piles have about 10 per shape; bodies placed inside each
  // other have up to one per other shape, and the work grows with the square of their count.
  size_t pairs_per_shape = 0;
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
  // and per child for compounds; static-static pairs are skipped. Returns an empty string, or
  // why it stopped, adding no contacts: the query's pair budget ran out.
  std::string FindContacts(const std::vector<CollisionPose>& poses, const ContactQuery& query,
                           std::vector<Contact>* out);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace guidesim
