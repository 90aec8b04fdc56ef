#pragma once
// The contact of an implicit deformable body (issue 11; shared/research/implicit-model.md,
// sections 1 and 3; the paper's section 2.1 after Gascuel 1993): the exact contact surface S
// and the pressure integrated over it.
//   against a rigid body: S is the rigid surface inside the flesh, p = k_a delta_a;
//   between two deformable bodies: S = {k_a delta_a = k_b delta_b} inside {delta_a > 0, delta_b > 0}
// with Hunt-Crossley damping p = k delta max(0, 1 + beta v_n) (v_n: the approach speed of the
// two material points along the normal; for a pair beta = (k_b beta_a + k_a beta_b)/(k_a + k_b)).
// The force on a is F = int_S p n_a dA, its torque int_S (P - x_a) x p n_a dA; b gets exactly
// -p n_a at the same points.
#include <vector>

#include "collision/collision.h"
#include "deform/field.h"
#include "math/types.h"

namespace guidesim::deform {

// A deformable body's flesh (scene key `deformable`).
struct Flesh {
  Core core;                     // in the body frame
  double thickness = 0;          // T (unit: m)
  double stiffness = 0;          // k (unit: N/m^3)
  double damping = 0;            // beta (unit: s/m)
};

// The flesh of a body whose `deformable` key the loader accepted (shape: sphere, capsule,
// box or cylinder; 0 < T < its smallest half-size).
Flesh FleshOf(const Shape& shape, const Deformable& deformable);
// The radius of a sphere about the body frame origin that holds the rest surface (m).
double BoundingRadius(const Flesh& flesh);

// Where a body is and how it moves at the instant of a quadrature (world frame).
struct Motion {
  Vec3 origin{0, 0, 0};          // the body frame's origin, the core's frame (unit: m)
  Mat3 rotation = Mat3::Identity();  // worldFromBody
  Vec3 com{0, 0, 0};             // centre of mass: torques are about it, v is its velocity (m)
  Vec3 v{0, 0, 0};               // (unit: m/s)
  Vec3 w{0, 0, 0};               // (unit: rad/s)
  Vec3 VelocityAt(const Vec3& p) const { return v + w.cross(p - com); }
  Vec3 ToBody(const Vec3& p) const { return rotation.transpose() * (p - origin); }
  Vec3 ToWorld(const Vec3& p) const { return origin + rotation * p; }
};

// The partner of a deformable body a in one pair: another deformable body (flesh), or a rigid
// body (its surface near a, as world pieces from CollisionWorld::SurfaceNear).
struct Partner {
  const Flesh* flesh = nullptr;                       // deformable partner; null: rigid
  const std::vector<SurfacePiece>* pieces = nullptr;  // rigid partner's surface (world)
  Motion motion;
};

// What the pressure of one pair does, at one instant. b gets -force at the same points.
struct Patch {
  bool touching = false;         // S is not empty
  Vec3 force{0, 0, 0};           // on a (unit: N)
  Vec3 torque_a{0, 0, 0};        // on a, about its centre of mass (unit: N m)
  Vec3 torque_b{0, 0, 0};        // on b, about its centre of mass, of -force (unit: N m)
  Vec3 normal{0, 1, 0};          // unit, into a: force's direction (the hint when no force)
  double normal_force = 0;       // force . normal (unit: N)
  double area = 0;               // of S (unit: m^2)
  Vec3 centre_of_pressure{0, 0, 0};  // int p P dA / int p dA, world (m); S's deepest point if p = 0
  double depth_a = 0, depth_b = 0;   // each body's largest compression on S (m); 0 for rigid
  // dF_n/dd, the pair's contact stiffness along the normal (unit: N/m): the substep guard's
  // omega^2 = stiffness / reduced mass.
  double stiffness = 0;
  // The same integrals of the pressure without its damping, k delta (force - elastic_force
  // is the Hunt-Crossley damping's part), and the pair's beta (unit: s/m): the step keeps
  // the damping from overshooting (lib/sim/flesh_contacts.cpp, LimitDamping).
  Vec3 elastic_force{0, 0, 0};       // on a (unit: N)
  Vec3 elastic_torque_a{0, 0, 0};    // (unit: N m)
  Vec3 elastic_torque_b{0, 0, 0};    // (unit: N m)
  double damping = 0;
};

// The pair's quadrature at the motions given. `normal_hint`: unit, from b towards a (into a),
// the detection's normal; the quadrature's polar grid lies in the plane perpendicular to it.
// Deterministic: a fixed order of fixed points.
Patch PairPatch(const Flesh& a, const Motion& ma, const Partner& b, const Vec3& normal_hint);

}  // namespace guidesim::deform
