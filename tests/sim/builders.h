#pragma once
// Small scene builders shared by the physics tests (Box2D's shared/ habit).
#include "scene/model.h"

namespace guidesim::test {

inline Model EmptyModel(double duration = 5) {
  Model m;
  m.file = "test.yaml";
  m.name = "test";
  m.duration = duration;
  m.materials.push_back(Material{});
  return m;
}

inline Body SphereBody(const std::string& name, double radius, const Vec3& position) {
  Body b;
  b.name = name;
  b.shape.kind = ShapeKind::kSphere;
  b.shape.radius = radius;
  b.position = position;
  b.material = 0;
  return b;
}

inline Body BoxBody(const std::string& name, const Vec3& size, const Vec3& position) {
  Body b;
  b.name = name;
  b.shape.kind = ShapeKind::kBox;
  b.shape.size = size;
  b.position = position;
  b.material = 0;
  return b;
}

// The static half-space n.x <= offset.
inline Body Ground(const Vec3& normal = Vec3::UnitY(), double offset = 0) {
  Body b;
  b.name = "ground";
  b.is_static = true;
  b.shape.kind = ShapeKind::kPlane;
  b.shape.normal = normal.normalized();
  b.shape.offset = offset;
  b.material = 0;
  return b;
}

// n capsule links (0.26 m each) hinged about Z end to end, from a static anchor at the
// origin, lying along +X: released, the chain falls and swings.
inline Model HingedChain(int n, double duration) {
  Model m = EmptyModel(duration);
  Body anchor = SphereBody("anchor", 0.02, Vec3::Zero());
  anchor.is_static = true;
  m.bodies.push_back(anchor);
  const double r = 0.03, len = 0.2, link = len + 2 * r;
  for (int i = 0; i < n; ++i) {
    Body b;
    b.name = "link" + std::to_string(i);
    b.shape.kind = ShapeKind::kCapsule;
    b.shape.radius = r;
    b.shape.length = len;
    b.position = Vec3((i + 0.5) * link, 0, 0);
    b.rotation = Quat(Eigen::AngleAxisd(kPi / 2, Vec3::UnitZ()));  // local Y along X
    b.material = 0;
    m.bodies.push_back(b);
    Joint j;
    j.type = JointType::kHinge;
    j.bodies = {i, i + 1};
    j.anchor = Vec3(i * link, 0, 0);
    j.axis = Vec3::UnitZ();
    m.joints.push_back(j);
  }
  return m;
}

}  // namespace guidesim::test
