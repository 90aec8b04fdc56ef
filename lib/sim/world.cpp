#include "sim/world.h"

#include <Eigen/Eigenvalues>
#include <cmath>

namespace guidesim {
namespace {

RigidInfo MakeRigidInfo(const Body& body) {
  RigidInfo info;
  info.is_static = body.is_static;
  if (body.is_static) return info;
  const MassProperties p = BodyMassProperties(body);
  info.mass = p.mass;
  info.inv_mass = p.mass > 0 ? 1.0 / p.mass : 0.0;
  info.com_local = p.com;
  info.inertia_body = p.inertia;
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

}  // namespace

World::World(const Model& model) : model_(model) {
  h_ = model.timestep / model.substeps;
  info_.reserve(model.bodies.size());
  state_.bodies.reserve(model.bodies.size());
  for (const Body& body : model.bodies) {
    const RigidInfo info = MakeRigidInfo(body);
    BodyState s;
    s.q = body.rotation.normalized();
    s.x = body.position + s.q * info.com_local;
    if (!body.is_static) {
      // The file's velocity is the centre of mass's, as in the CSV.
      s.v = body.velocity;
      s.w = body.angular_velocity;
    }
    info_.push_back(info);
    state_.bodies.push_back(s);
  }
}

Vec3 World::OriginPosition(size_t i, const BodyState& s) const {
  return s.x - s.q * info_[i].com_local;
}

Vec3 World::OriginPosition(size_t i) const { return OriginPosition(i, state_.bodies[i]); }

Vec3 World::AngularMomentum(size_t i) const {
  const BodyState& s = state_.bodies[i];
  const Mat3 R = s.q.toRotationMatrix();
  return R * info_[i].inertia_body * R.transpose() * s.w;
}

double World::KineticEnergy(size_t i) const {
  const BodyState& s = state_.bodies[i];
  return 0.5 * info_[i].mass * s.v.squaredNorm() + 0.5 * s.w.dot(AngularMomentum(i));
}

// The paper's animation step (Figure 2). The guidance phases (sense, target, actuate) come
// with the actuators; the loader refuses scenes with actuators until then. The physics runs
// as `substeps` substeps of h = dt / substeps.
void World::Step(const SubstepObserver& observer) {
  for (int k = 0; k < model_.substeps; ++k) {
    if (observer) {
      const State before = state_;
      Substep();
      observer(before, state_);
    } else {
      Substep();
    }
  }
  ++state_.step;
}

// One physics substep: integrate every dynamic body (contacts come in the contacts issue).
void World::Substep() {
  for (size_t i = 0; i < state_.bodies.size(); ++i) {
    if (info_[i].is_static) continue;
    BodyState& b = state_.bodies[i];
    IntegrateLinear(b);
    IntegrateAngular(i, b);
  }
  ++state_.substep;
  // From the count, never accumulated. Dividing by the substep rate (an exact integer for
  // the usual timesteps) gives the correctly rounded time, so 0.22 s reads "0.22".
  state_.time = static_cast<double>(state_.substep) / (model_.substeps / model_.timestep);
}

// Semi-implicit (symplectic) Euler: v += h g, then x += h v. For a constant acceleration a
// this gives after n substeps x = x0 + v0 t + a t^2 / 2 + a h t / 2 (first order in h).
void World::IntegrateLinear(BodyState& b) const {
  b.v += h_ * model_.gravity;
  b.x += h_ * b.v;
}

// Torque-free rotation over h, gyroscopic term included. Isotropic bodies rotate about their
// fixed angular velocity exactly. Other bodies use the symmetric splitting of the free rigid
// body (McLachlan 1993; Touma & Wisdom 1994): the kinetic energy sum_i L_i^2 / (2 J_i) is split
// into its three principal terms, each of which is an exact rotation about one principal axis,
// composed as 1(h/2) 2(h/2) 3(h) 2(h/2) 1(h/2). Every sub-flow keeps the world angular momentum
// exactly, and the energy error stays bounded at O(h^2) with no drift.
void World::IntegrateAngular(size_t i, BodyState& b) const {
  const RigidInfo& info = info_[i];
  if (info.isotropic) {
    b.q = (QuatFromRotationVector(b.w * h_) * b.q).normalized();
    return;
  }
  Quat world_from_principal = b.q * info.body_from_principal;
  const Vec3& J = info.principal_moments;
  Vec3 L = J.cwiseProduct(world_from_principal.conjugate() * b.w);  // principal frame
  auto rotate_about = [&](int axis, double tau) {
    const double angle = L[axis] / J[axis] * tau;
    const Quat r(Eigen::AngleAxisd(angle, Vec3::Unit(axis)));
    world_from_principal = world_from_principal * r;
    L = r.conjugate() * L;
  };
  rotate_about(0, 0.5 * h_);
  rotate_about(1, 0.5 * h_);
  rotate_about(2, h_);
  rotate_about(1, 0.5 * h_);
  rotate_about(0, 0.5 * h_);
  world_from_principal.normalize();
  b.q = (world_from_principal * info.body_from_principal.conjugate()).normalized();
  b.w = world_from_principal * L.cwiseQuotient(J);
}

}  // namespace guidesim
