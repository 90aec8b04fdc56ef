#pragma once
// The implicit deformable model's field (issue 11; shared/research/implicit-model.md, section
// 1; the paper's section 2.1 after Gascuel 1993): a deformable body is a rigid core carrying
// flesh of thickness T. Its rest surface is at distance T from the core; the depth
//     delta(P) = T - dist(P, core)        (m; positive in the flesh, |grad delta| = 1)
// and the pressure p = k delta (k in N/m^3). This file is the geometry and the closed forms
// only: no contact, no simulation (those come with the rest of the issue).
#include "math/types.h"
#include "scene/model.h"

namespace guidesim::deform {

// The core of a deformable body, in its body frame: the rest shape shrunk by T.
//   sphere of radius R      -> a ball of radius R - T about the origin (a point when R = T)
//   capsule (R, length L)   -> a capsule of radius R - T on the same segment (Y axis)
//   box of half sizes H     -> a box of half sizes H - T (the rest surface: a box rounded by T)
//   cylinder (R, length L)  -> a cylinder of radius R - T and length L - 2T (Y axis)
struct Core {
  enum class Kind { kBall, kCapsule, kBox, kCylinder };
  Kind kind = Kind::kBall;
  double radius = 0;             // ball, capsule, cylinder (m; >= 0)
  double half_length = 0;        // capsule: half its segment; cylinder: half its height (m)
  Vec3 half_size{0, 0, 0};       // box (m)
};

// The core of `shape` under flesh of thickness T. False when the shape has no core of that
// thickness (T <= 0, T past the shape's smallest half-size, or a shape kind without one).
bool CoreOf(const Shape& shape, double thickness, Core* out);

// Distance from the body-frame point p to the (solid) core: 0 inside it (m).
double CoreDistance(const Core& core, const Vec3& p);

// delta(p) = T - CoreDistance(core, p) (m): T on the core, 0 on the rest surface.
inline double Depth(const Core& core, double thickness, const Vec3& p) {
  return thickness - CoreDistance(core, p);
}

// Gascuel's C1 lateral bulge h(r) (display only), r the distance outside the partner's rest
// surface: h(0) = 0, h'(0) = slope, h(w/2) = M, h'(w/2) = 0, h(w) = h'(w) = 0, 0 past w.
//   r in [0, w/2]: c3 r^3 + c2 r^2 + slope r,  c3 = 4 (w slope - 4M) / w^3, c2 = 4 (3M - w slope) / w^2
//   r in [w/2, w]: (4M / w^3) (r - w)^2 (4r - w)
// (Parsip's second branch is wrong; this is the one whose values the research note checks.)
double Bulge(double r, double width, double amplitude, double slope = 1);
// The bulge's conditions: no fold, M < w/3 (min h' = -3M/w > -1), and one hump, M >= w h'(0)/6.
bool BulgeHasNoFold(double width, double amplitude);
bool BulgeHasOneHump(double width, double amplitude, double slope = 1);

// Closed forms of a deformable ball of outer radius R pressed by d (0 <= d < T) onto a rigid
// plane, exact for any d < T (research note, section 1):
inline double SpherePlaneForce(double k, double R, double d) {  // F = pi k d^2 (R - 2d/3), N
  return kPi * k * d * d * (R - 2 * d / 3);
}
inline double SpherePlaneStiffness(double k, double R, double d) {  // K = dF/dd = 2 pi k d (R - d)
  return 2 * kPi * k * d * (R - d);
}
inline double SpherePlaneEnergy(double k, double R, double d) {  // U = pi k (R d^3/3 - d^4/6), J
  return kPi * k * (R * d * d * d / 3 - d * d * d * d / 6);
}
inline double SpherePlaneContactRadius(double R, double d) {  // a = sqrt(2 R d - d^2), m
  return std::sqrt(2 * R * d - d * d);
}

}  // namespace guidesim::deform

namespace guidesim::deform {

// The pressure a deformable ball exerts on a rigid plane, integrated over its flat contact
// patch S (the plane inside the flesh): p = k delta max(0, 1 + beta v_n) (Hunt-Crossley),
// v_n the approach speed of the ball's material point and the plane along the normal.
struct PatchForce {
  Vec3 force{0, 0, 0};           // on the ball (N); the plane gets the opposite
  Vec3 torque{0, 0, 0};          // on the ball, about its centre (N m)
  double area = 0;               // of S (m^2)
  Vec3 centre_of_pressure{0, 0, 0};  // world (m); the patch centre when there is no force
  double depth = 0;              // the ball's largest compression on S (m)
};

// A ball core of radius r0 at `centre` moving at v, spinning at w, flesh T, stiffness k
// (N/m^3), dissipation beta (s/m), against the static plane {x : normal . x = offset} (the
// ball on the side the unit normal points to). The compression must stay below T (past it
// the cores collide as rigid bodies). In u = |P - centre|, dA = 2 pi u du on the patch and
// delta = r0 + T - u, so the static force is a polynomial in u, integrated exactly by Gauss.
PatchForce BallOnPlane(const Vec3& centre, const Vec3& v, const Vec3& w, double r0, double T,
                       double k, double beta, const Vec3& normal, double offset);

}  // namespace guidesim::deform
