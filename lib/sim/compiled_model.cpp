#include "sim/compiled_model.h"

#include <limits>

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
  // A body a script spawns has no time of its own (World::SpawnBodies never wakes it).
  info.spawn_time = body.spawn_by_script ? std::numeric_limits<double>::infinity() : body.spawn_time;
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

std::vector<std::array<int, 2>> WatchedPairs(const Model& model) {
  std::vector<std::array<int, 2>> pairs;
  for (const Script& script : model.scripts) {
    for (const ScriptStateDef& st : script.states) {
      for (const ScriptTransition& t : st.transitions) {
        if (t.when.kind != ScriptEvent::Kind::kContact) continue;
        const std::array<int, 2> pair{std::min(t.when.bodies[0], t.when.bodies[1]),
                                      std::max(t.when.bodies[0], t.when.bodies[1])};
        if (std::find(pairs.begin(), pairs.end(), pair) == pairs.end()) pairs.push_back(pair);
      }
    }
  }
  return pairs;
}

int PathDistEvents(const Model& model) {
  int n = 0;
  for (const Script& script : model.scripts) {
    for (const ScriptStateDef& st : script.states) {
      for (const ScriptTransition& t : st.transitions) n += t.when.kind == ScriptEvent::Kind::kPathDist;
    }
  }
  return n;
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
      rotation_paths[i].emplace(body.rotation_actuator->keys, body.rotation_actuator->loop,
                                body.rotation_actuator->turns);
    }
  }
  // The scripts: their set_path paths, and the transitions' slots.
  watched_pairs = WatchedPairs(m);
  for (const Script& script : m.scripts) {
    std::vector<int>& first = first_transition.emplace_back();
    for (const ScriptStateDef& st : script.states) {
      first.push_back(static_cast<int>(event_slot.size()));
      for (const ScriptAction& a : st.enter) {
        if (a.kind != ScriptAction::Kind::kSetPath) continue;
        // The reader numbers the slots in this order (file order), one kind at a time.
        if (a.actuator.kind == ActuatorKind::kTranslation) {
          script_paths.emplace_back(a.keys, a.tension, a.loop);
        } else {
          script_rotation_paths.emplace_back(a.rotation_keys, a.loop, a.rotation_turns);
        }
      }
      for (const ScriptTransition& t : st.transitions) {
        int slot = -1;
        if (t.when.kind == ScriptEvent::Kind::kContact) {
          const std::array<int, 2> pair{std::min(t.when.bodies[0], t.when.bodies[1]),
                                        std::max(t.when.bodies[0], t.when.bodies[1])};
          slot = static_cast<int>(std::find(watched_pairs.begin(), watched_pairs.end(), pair) -
                                  watched_pairs.begin());
        } else if (t.when.kind == ScriptEvent::Kind::kPathDist) {
          slot = path_dist_events++;
        }
        event_slot.push_back(slot);
      }
    }
  }
  // Joined bodies never collide with each other.
  for (const Joint& j : m.joints) {
    collision.IgnorePair(std::min(j.bodies[0], j.bodies[1]), std::max(j.bodies[0], j.bodies[1]));
  }
}

}  // namespace guidesim
