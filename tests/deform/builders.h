#pragma once
// Builders shared by the tests and the benchmark of lib/deform: flesh of each core kind,
// a motionless placement, curved pieces, planes and the faces of an axis-aligned box as
// SurfacePieces.
#include <utility>
#include <vector>

#include "collision/collision.h"
#include "deform/contact.h"

namespace guidesim::deform::test {

// A ball of outer radius R under flesh T (its core a ball of radius R - T).
inline Flesh Ball(double R, double T, double k = 1e5, double beta = 0) {
  Flesh f;
  f.core.kind = Core::Kind::kBall;
  f.core.radius = R - T;
  f.thickness = T;
  f.stiffness = k;
  f.damping = beta;
  return f;
}

inline Flesh Capsule(double R, double half_length, double T, double k) {
  Flesh f = Ball(R, T, k);
  f.core.kind = Core::Kind::kCapsule;
  f.core.half_length = half_length;
  return f;
}

inline Flesh BoxFlesh(const Vec3& core_half, double T, double k) {
  Flesh f;
  f.core.kind = Core::Kind::kBox;
  f.core.half_size = core_half;
  f.thickness = T;
  f.stiffness = k;
  return f;
}

inline Flesh CylinderFlesh(double core_radius, double core_half_length, double T, double k) {
  Flesh f;
  f.core.kind = Core::Kind::kCylinder;
  f.core.radius = core_radius;
  f.core.half_length = core_half_length;
  f.thickness = T;
  f.stiffness = k;
  return f;
}

inline Motion At(const Vec3& origin, const Mat3& rotation = Mat3::Identity()) {
  Motion m;
  m.origin = origin;
  m.com = origin;
  m.rotation = rotation;
  return m;
}

// A curved rigid piece (sphere, capsule, cylinder) about `centre`, its axis rotation's Y.
inline SurfacePiece Curved(SurfacePiece::Kind kind, const Vec3& centre, double radius, double half,
                           const Mat3& rotation = Mat3::Identity()) {
  SurfacePiece s;
  s.kind = kind;
  s.centre = centre;
  s.radius = radius;
  s.half_length = half;
  s.rotation = rotation;
  return s;
}

inline SurfacePiece Plane(const Vec3& n, double offset) {
  SurfacePiece s;
  s.kind = SurfacePiece::Kind::kPlane;
  s.normal = n.normalized();
  s.offset = offset;
  return s;
}

// The 6 faces of the box centre +- half (axis-aligned), counter-clockwise seen from outside.
inline std::vector<SurfacePiece> BoxFaces(const Vec3& centre, const Vec3& half) {
  std::vector<SurfacePiece> out;
  for (int axis = 0; axis < 3; ++axis) {
    for (int sign = -1; sign <= 1; sign += 2) {
      Vec3 n = Vec3::Zero();
      n[axis] = sign;
      const int i = (axis + 1) % 3, j = (axis + 2) % 3;
      Vec3 a = Vec3::Zero(), b = Vec3::Zero();
      a[i] = half[i];
      b[j] = half[j];
      const Vec3 fc = centre + n * half[axis];
      SurfacePiece s;
      s.kind = SurfacePiece::Kind::kPolygon;
      s.normal = n;
      s.offset = n.dot(fc);
      std::vector<Vec3> q = {fc - a - b, fc + a - b, fc + a + b, fc - a + b};
      // (i, j, axis) is right-handed: this order is counter-clockwise about +axis.
      if (sign < 0) std::swap(q[1], q[3]);
      s.polygon = q;
      out.push_back(s);
    }
  }
  return out;
}

}  // namespace guidesim::deform::test
