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

}  // namespace guidesim::test
