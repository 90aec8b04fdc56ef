#include "sim/compiled_model.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "sim/mass.h"

namespace guidesim {
namespace {

// Radius of a sphere about `centre` that holds the shape (unit: m).
double BoundingRadius(const Shape& shape, const Vec3& centre) {
  switch (shape.kind) {
    case ShapeKind::kSphere: return centre.norm() + shape.radius;
    case ShapeKind::kBox: return centre.norm() + 0.5 * shape.size.norm();
    case ShapeKind::kCapsule: return centre.norm() + shape.radius + 0.5 * shape.length;
    case ShapeKind::kCylinder:
      return centre.norm() + std::hypot(shape.radius, 0.5 * shape.length);
    case ShapeKind::kMesh: {
      double r = 0;
      if (shape.mesh.triangles) {
        for (const Vec3& v : shape.mesh.triangles->vertices) r = std::max(r, (v - centre).norm());
      }
      return r;
    }
    case ShapeKind::kCompound: {
      double r = 0;
      for (const ShapeChild& c : shape.children) {
        r = std::max(r, BoundingRadius(c.shape, c.rotation.conjugate() * (centre - c.position)));
      }
      return r;
    }
    case ShapeKind::kPlane: return 0;
  }
  return 0;
}

RigidInfo MakeRigidInfo(const Body& body) {
  RigidInfo info;
  info.is_static = body.is_static;
  info.spawn_time = body.spawn_time;
  if (body.is_static) return info;
  const MassProperties p = BodyMassProperties(body);
  info.mass = p.mass;
  info.inv_mass = p.mass > 0 ? 1.0 / p.mass : 0.0;
  info.com_local = p.com;
  info.inertia_body = p.inertia;
  info.bounding_radius = BoundingRadius(body.shape, p.com);
  // Principal axes: J = P diag(moments) P^T with P a proper rotation.
  Eigen::SelfAdjointEigenSolver<Mat3> eig(p.inertia);
  Mat3 P = eig.eigenvectors();
  if (P.determinant() < 0) P.col(2) = -P.col(2);
  info.principal_moments = eig.eigenvalues();
  info.body_from_principal = Quat(P).normalized();
  const Vec3& m = info.principal_moments;
  info.isotropic = (m.maxCoeff() - m.minCoeff()) <= 1e-12 * m.maxCoeff();
  return info;
}

// The poses at t = 0 as solver bodies: where the joints take their frames from.
std::vector<SolverBody> InitialPoses(const Model& model, const std::vector<RigidInfo>& info) {
  std::vector<SolverBody> bodies(model.bodies.size());
  for (size_t i = 0; i < bodies.size(); ++i) {
    bodies[i].q = model.bodies[i].rotation.normalized();
    bodies[i].x = model.bodies[i].position + bodies[i].q * info[i].com_local;
  }
  return bodies;
}

std::vector<RigidInfo> MakeInfo(const Model& model) {
  std::vector<RigidInfo> info;
  info.reserve(model.bodies.size());
  for (const Body& body : model.bodies) info.push_back(MakeRigidInfo(body));
  return info;
}

}  // namespace

Model CoreModel(const Model& model) {
  Model out = model;
  for (Body& body : out.bodies) {
    if (!body.deformable) continue;
    const double T = body.deformable->thickness;
    Shape& s = body.shape;
    switch (s.kind) {
      case ShapeKind::kSphere:
      case ShapeKind::kCapsule:
        s.radius -= T;
        break;
      case ShapeKind::kBox:
        s.size -= Vec3::Constant(2 * T);
        break;
      case ShapeKind::kCylinder:
        s.radius -= T;
        s.length -= 2 * T;
        break;
      default:
        break;  // the loader allows no other shape
    }
  }
  return out;
}

CompiledModel::CompiledModel(const Model& m)
    : model(m),
      h(m.timestep / m.substeps),
      info(MakeInfo(m)),
      core_model(CoreModel(m)),
      collision(core_model),
      joints(m, InitialPoses(m, info)) {
  const size_t n = m.bodies.size();
  paths.resize(n);
  rotation_paths.resize(n);
  flesh.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const Body& body = m.bodies[i];
    if (!body.deformable) continue;
    FleshInfo f;
    f.flesh = deform::FleshOf(body.shape, *body.deformable);
    f.display = deform::MakeDisplayMesh(f.flesh, deform::kSceneDisplayDetail);
    f.bulge.ratio = body.deformable->bulge;
    f.bulge.width = body.deformable->bulge_width;
    flesh[i] = std::move(f);
    has_flesh = true;
  }
  for (size_t i = 0; i < n; ++i) {
    const Body& body = m.bodies[i];
    friction.push_back(body.friction);
    restitution.push_back(body.restitution);
    if (body.translation) {
      paths[i].emplace(body.translation->keys, body.translation->tension, body.translation->loop);
    }
    if (body.rotation_actuator) {
      rotation_paths[i].emplace(body.rotation_actuator->keys, body.rotation_actuator->loop);
    }
  }
  // Joined bodies never collide with each other.
  for (const Joint& j : m.joints) {
    collision.IgnorePair(std::min(j.bodies[0], j.bodies[1]), std::max(j.bodies[0], j.bodies[1]));
  }
}

}  // namespace guidesim
