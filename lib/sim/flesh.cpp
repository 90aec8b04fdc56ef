#include "sim/flesh.h"

#include <algorithm>
#include <cmath>

#include "sim/soft.h"

namespace guidesim {

deform::Motion FleshContacts::MotionOf(int body, const SolverBody& s) const {
  deform::Motion m;
  m.rotation = s.q.toRotationMatrix();
  m.com = s.x;
  m.origin = s.x - m.rotation * model_.info[static_cast<size_t>(body)].com_local;
  m.v = s.v;
  m.w = s.w;
  return m;
}

void FleshContacts::QueryPieces(FleshPair& p, const SolverBody& sa, const SolverBody& sb,
                                double reach) {
  const FleshInfo& fa = *model_.flesh[static_cast<size_t>(p.a)];
  const Vec3 origin_a = sa.x - sa.q * model_.info[static_cast<size_t>(p.a)].com_local;
  const double r = deform::BoundingRadius(fa.flesh) + reach;
  CollisionPose pose;
  pose.position = sb.x - sb.q * model_.info[static_cast<size_t>(p.b)].com_local;
  pose.rotation = sb.q;
  model_.collision.SurfaceNear(p.b, pose, origin_a - Vec3::Constant(r), origin_a + Vec3::Constant(r),
                               &p.pieces);
}

void FleshContacts::Find(const std::vector<Contact>& contacts,
                         const std::vector<SolverBody>& bodies,
                         const std::vector<double>& motion_margins) {
  pairs_.clear();
  reach_.clear();
  first_kick_ = false;
  for (size_t k = 0; k < contacts.size();) {
    const int ba = contacts[k].body_a, bb = contacts[k].body_b;
    size_t deepest = k, end = k;
    for (; end < contacts.size() && contacts[end].body_a == ba && contacts[end].body_b == bb; ++end) {
      if (contacts[end].separation < contacts[deepest].separation) deepest = end;
    }
    const Contact& c = contacts[deepest];
    k = end;
    const auto& fa = model_.flesh[static_cast<size_t>(ba)];
    const auto& fb = model_.flesh[static_cast<size_t>(bb)];
    if (!fa && !fb) continue;
    FleshPair& p = pairs_.emplace_back();
    if (fa) {
      p.a = ba;
      p.b = bb;
      p.normal = -c.normal;  // the contact's normal runs from body_a to body_b
    } else {
      p.a = bb;
      p.b = ba;
      p.normal = c.normal;
    }
    const double ta = fa ? fa->flesh.thickness : 0, tb = fb ? fb->flesh.thickness : 0;
    p.gap = c.separation - (ta + tb);
    p.static_partner = model_.info[static_cast<size_t>(p.b)].is_static;
    p.friction = std::sqrt(model_.friction[static_cast<size_t>(ba)] *
                           model_.friction[static_cast<size_t>(bb)]);
    const double reach = motion_margins[static_cast<size_t>(ba)] + motion_margins[static_cast<size_t>(bb)];
    reach_.push_back(reach);
    if (!model_.flesh[static_cast<size_t>(p.b)]) {
      QueryPieces(p, bodies[static_cast<size_t>(p.a)], bodies[static_cast<size_t>(p.b)], reach);
    }
  }
}

deform::Patch FleshContacts::Evaluate(FleshPair& p, const std::vector<SolverBody>& bodies,
                                      bool refresh_pieces, const Vec3& shift) {
  const SolverBody& sa = bodies[static_cast<size_t>(p.a)];
  const SolverBody& sb = bodies[static_cast<size_t>(p.b)];
  deform::Motion ma = MotionOf(p.a, sa);
  ma.origin += shift;
  ma.com += shift;
  deform::Partner partner;
  partner.motion = MotionOf(p.b, sb);
  if (const auto& fb = model_.flesh[static_cast<size_t>(p.b)]) {
    partner.flesh = &fb->flesh;
  } else {
    // A moving rigid partner's faces move with it; a static one's were found once.
    if (refresh_pieces && !p.static_partner) {
      QueryPieces(p, sa, sb, reach_[static_cast<size_t>(&p - pairs_.data())]);
    }
    partner.pieces = &p.pieces;
  }
  deform::Patch patch =
      deform::PairPatch(model_.flesh[static_cast<size_t>(p.a)]->flesh, ma, partner, p.normal);
  if (p.stiffness_scale != 1) {
    // The pressure is linear in the stiffness (and S does not move when both scale alike).
    patch.force *= p.stiffness_scale;
    patch.torque_a *= p.stiffness_scale;
    patch.torque_b *= p.stiffness_scale;
    patch.normal_force *= p.stiffness_scale;
    patch.stiffness *= p.stiffness_scale;
  }
  return patch;
}

// omega^2 = K / mu at the compression the impact will reach (shared/research/implicit-model.md,
// section 2, "Adaptive substeps"): the pair's force is taken as a power law F = c d^m near its
// state (m = K d / F from the quadrature, 2 for a ball, 1 for a flat face), its energy
// U = F d / (m + 1), and the deepest compression follows from U(d_max) = U(d) + mu u^2 / 2, u
// the closing speed. A pair still apart but closing within the timestep is probed at a
// compression of half the thinner flesh for its c and m.
int FleshContacts::ChooseSubsteps(const std::vector<SolverBody>& bodies, int configured,
                                  int last, double dt, bool* capped) {
  *capped = false;
  int n = configured;
  double hold = 0;  // the count the stiffest current contact needs to keep omega h <= kHoldOmegaH
  for (FleshPair& p : pairs_) {
    p.stiffness_scale = 1;
    p.patch = Evaluate(p, bodies, /*refresh_pieces=*/false);
    const SolverBody& A = bodies[static_cast<size_t>(p.a)];
    const SolverBody& B = bodies[static_cast<size_t>(p.b)];
    const double inv = A.inv_mass + B.inv_mass;
    if (!(inv > 0)) continue;
    const double mu = 1 / inv;
    const double u = std::max(0.0, (B.v - A.v).dot(p.normal));  // closing speed (m/s)
    double k_max = 0;
    const deform::Patch& now = p.patch;
    const double d = now.depth_a + now.depth_b;
    if (now.normal_force > 0 && now.stiffness > 0 && d > 0) {
      hold = std::max(hold, dt * std::sqrt(now.stiffness / mu) / kHoldOmegaH);
      const double m = std::clamp(now.stiffness * d / now.normal_force, 1.0, 3.0);
      const double U = now.normal_force * d / (m + 1);
      const double d_max = d * std::pow((U + 0.5 * mu * u * u) / U, 1 / (m + 1));
      k_max = now.stiffness * std::pow(d_max / d, m - 1);
    } else if (u > 0 && p.gap < u * dt) {
      const auto& fb = model_.flesh[static_cast<size_t>(p.b)];
      double t_min = model_.flesh[static_cast<size_t>(p.a)]->flesh.thickness;
      if (fb) t_min = std::min(t_min, fb->flesh.thickness);
      const double d_p = 0.5 * t_min;
      const deform::Patch probe =
          Evaluate(p, bodies, false, -(std::max(p.gap, 0.0) + d_p) * p.normal);
      const double dp = probe.depth_a + probe.depth_b;
      if (probe.normal_force > 0 && probe.stiffness > 0 && dp > 0) {
        const double m = std::clamp(probe.stiffness * dp / probe.normal_force, 1.0, 3.0);
        const double c = probe.normal_force / std::pow(dp, m);
        const double d_max = std::pow((m + 1) * mu * u * u / (2 * c), 1 / (m + 1));
        k_max = m * c * std::pow(d_max, m - 1);
      }
    }
    if (!(k_max > 0)) continue;
    const double need = std::ceil(dt * std::sqrt(k_max / mu) / kOmegaH);
    if (need > kMaxSubsteps) {
      // omega scales with sqrt(k): the stiffness kMaxSubsteps substeps can integrate.
      *capped = true;
      n = kMaxSubsteps;
      p.stiffness_scale = std::pow(kMaxSubsteps / need, 2);
      const double s = p.stiffness_scale;
      p.patch.force *= s;
      p.patch.torque_a *= s;
      p.patch.torque_b *= s;
      p.patch.normal_force *= s;
      p.patch.stiffness *= s;
    } else {
      n = std::max(n, static_cast<int>(need));
    }
  }
  // A stiff contact in progress keeps the count it began with (up to the count it would need).
  n = std::max(n, std::min(last, static_cast<int>(std::min(std::ceil(hold), 1e9))));
  first_kick_ = true;
  return std::min(n, kMaxSubsteps);
}

void FleshContacts::Impulse(std::vector<SolverBody>* bodies, double dt) const {
  for (const FleshPair& p : pairs_) {
    if (!p.patch.touching) continue;
    SolverBody& A = (*bodies)[static_cast<size_t>(p.a)];
    SolverBody& B = (*bodies)[static_cast<size_t>(p.b)];
    if (A.inv_mass > 0) {
      A.v += dt * A.inv_mass * p.patch.force;
      A.w += dt * (A.inv_inertia * p.patch.torque_a);
    }
    if (B.inv_mass > 0) {
      B.v -= dt * B.inv_mass * p.patch.force;
      B.w += dt * (B.inv_inertia * p.patch.torque_b);
    }
  }
}

void FleshContacts::Kick(std::vector<SolverBody>* bodies, double h) {
  // Every patch at the substep-start state first, then the impulses (no order dependence).
  if (!first_kick_) {
    for (FleshPair& p : pairs_) p.patch = Evaluate(p, *bodies, /*refresh_pieces=*/true);
  }
  first_kick_ = false;
  for (FleshPair& p : pairs_) {
    SolverBody& A = (*bodies)[static_cast<size_t>(p.a)];
    SolverBody& B = (*bodies)[static_cast<size_t>(p.b)];
    p.lambda_t1 = p.lambda_t2 = 0;
    p.limit = 0;
    const deform::Patch& patch = p.patch;
    if (!patch.touching) continue;
    if (A.inv_mass > 0) {
      A.v += h * A.inv_mass * patch.force;
      A.w += h * (A.inv_inertia * patch.torque_a);
    }
    if (B.inv_mass > 0) {
      B.v -= h * B.inv_mass * patch.force;
      B.w += h * (B.inv_inertia * patch.torque_b);
    }
    // Coulomb friction on S: one row pair at the centre of pressure, bounded by mu h F_n.
    p.ra = patch.centre_of_pressure - A.x;
    p.rb = patch.centre_of_pressure - B.x;
    Perpendiculars(patch.normal, &p.t1, &p.t2);
    p.tangent_mass1 = EffectiveMass(A, p.ra, B, p.rb, p.t1);
    p.tangent_mass2 = EffectiveMass(A, p.ra, B, p.rb, p.t2);
    p.limit = p.friction * h * std::max(0.0, patch.normal_force);
  }
}

void FleshContacts::SolveFriction(std::vector<SolverBody>* bodies) {
  for (FleshPair& p : pairs_) {
    if (!(p.limit > 0)) continue;
    SolverBody& A = (*bodies)[static_cast<size_t>(p.a)];
    SolverBody& B = (*bodies)[static_cast<size_t>(p.b)];
    const Vec3 dv = RelativeVelocity(A, p.ra, B, p.rb);
    double t1 = p.lambda_t1 - p.tangent_mass1 * p.t1.dot(dv);
    double t2 = p.lambda_t2 - p.tangent_mass2 * p.t2.dot(dv);
    const double len = std::sqrt(t1 * t1 + t2 * t2);
    if (len > p.limit) {
      t1 *= p.limit / len;
      t2 *= p.limit / len;
    }
    const Vec3 P = (t1 - p.lambda_t1) * p.t1 + (t2 - p.lambda_t2) * p.t2;
    p.lambda_t1 = t1;
    p.lambda_t2 = t2;
    if (P.squaredNorm() != 0) ApplyImpulse(A, p.ra, B, p.rb, P);
  }
}

}  // namespace guidesim
