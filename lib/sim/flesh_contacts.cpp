#include "sim/flesh_contacts.h"

#include <algorithm>
#include <cmath>

#include "sim/soft.h"

namespace guidesim {

namespace {

// The pressure is linear in the stiffness (and S does not move when both scale alike).
void ScaleStiffness(deform::Patch* patch, double s) {
  patch->force *= s;
  patch->torque_a *= s;
  patch->torque_b *= s;
  patch->elastic_force *= s;
  patch->elastic_torque_a *= s;
  patch->elastic_torque_b *= s;
  patch->normal_force *= s;
  patch->stiffness *= s;
}

// The Hunt-Crossley damping over one substep h, kept from overshooting. Its force is D v_n
// along the normal at the centre of pressure, D = beta F_el (N s/m: the derivative of
// int k delta (1 + beta v_n) dA in v_n where no point is clamped, its bound elsewhere), so
// its explicit impulse h D v_n changes the closing speed v_n by the fraction x = h D / mu_n,
// mu_n the pair's effective mass along the normal there. Past x = 1 it would turn an
// approach into a separation (past x = 2, faster than the approach: a ball of beta = 400 s/m
// dropped 2.3 m on k = 5e10 N/m^3 left the floor with 1e5 times its energy), which no
// damping does. So for x > 1 the damping's part of the patch (force - elastic_force) is
// scaled by 1/x: its impulse then stops the closing, no more. For x <= 1 (every contact of
// the shipped scenes) it is the explicit force, bit for bit. The elastic part stays
// explicit: the substep guard keeps its omega h small.
void LimitDamping(deform::Patch* patch, const SolverBody& A, const SolverBody& B, double h) {
  if (!(patch->damping > 0) || !patch->touching) return;
  const double fe = patch->elastic_force.norm();
  if (!(fe > 0)) return;
  const Vec3 n = patch->elastic_force / fe;
  const Vec3 ra = patch->centre_of_pressure - A.x, rb = patch->centre_of_pressure - B.x;
  const double mu = EffectiveMass(A, ra, B, rb, n);
  if (!(mu > 0)) return;
  const double x = h * patch->damping * fe / mu;
  if (!(x > 1)) return;
  const double s = 1 / x;
  patch->force = patch->elastic_force + s * (patch->force - patch->elastic_force);
  patch->torque_a = patch->elastic_torque_a + s * (patch->torque_a - patch->elastic_torque_a);
  patch->torque_b = patch->elastic_torque_b + s * (patch->torque_b - patch->elastic_torque_b);
  const double fn = patch->force.norm();
  if (fn > 0) patch->normal = patch->force / fn;
  patch->normal_force = patch->force.dot(patch->normal);
}

// The deepest compression x >= 0 of a contact whose force is the power law F = c x^m, that
// starts at x = 0 with the energy E (J) and is pushed in by the constant force f = mu a
// (N; gravity's or an actuator's, a >= 0 closing): the root of c x^(m+1) / (m+1) - f x = E.
// The left side is convex with value 0 at 0, so Newton from the right of the root converges
// monotonically; x0 below makes the left side >= E + f x0 (each of its two halves covers one).
double DeepestCompression(double c, double m, double E, double f) {
  const double e = std::max(E, 0.0), push = std::max(f, 0.0);
  double x = std::max(std::pow(2 * (m + 1) * e / c, 1 / (m + 1)),
                      std::pow(2 * (m + 1) * push / c, 1 / m));
  for (int it = 0; it < 60 && x > 0; ++it) {
    const double g = c * std::pow(x, m + 1) / (m + 1) - push * x - e;
    const double dg = c * std::pow(x, m) - push;
    if (!(dg > 0) || !(g > 0)) break;
    const double next = x - g / dg;
    if (!(next < x)) break;
    x = next;
  }
  return x;
}

}  // namespace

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
  // A pair still pressed keeps the softening it has (ChooseSubsteps).
  held_.clear();
  for (const FleshPair& p : pairs_) {
    if (p.patch.touching && p.stiffness_scale < 1) held_.push_back({p.a, p.b, p.stiffness_scale});
  }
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
    for (const Held& h : held_) {
      if (h.a == p.a && h.b == p.b) p.stiffness_scale = h.scale;
    }
    const double ta = fa ? fa->flesh.thickness : 0, tb = fb ? fb->flesh.thickness : 0;
    p.gap = c.separation - (ta + tb);
    p.point = 0.5 * (c.point_a + c.point_b);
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
    ScaleStiffness(&patch, p.stiffness_scale);
  }
  return patch;
}


// The impact of pair p (sim/impact.h): its elastic force sampled along the normal at
// compressions x_j = x0 + (t - x0) 2^(j - kProbes), j = 1..kProbes, t the thinner flesh (one
// more sample each time, the shallowest first, until the energy is spent), the body a moved
// by `gap` + x_j - x0 towards b. `start`: the state's own compression and force.
ImpactPrediction FleshContacts::ProbeImpact(FleshPair& p, const std::vector<SolverBody>& bodies,
                                            const ForceSample& start, double gap, double t,
                                            double energy, double push) {
  std::vector<ForceSample>& s = probe_samples_;
  s.assign(1, start);
  ImpactPrediction out;
  for (int j = 1; j <= kProbes; ++j) {
    const double x = start.x + (t - start.x) * std::ldexp(1.0, j - kProbes);
    const deform::Patch probe = Evaluate(p, bodies, false, -(gap + x - start.x) * p.normal);
    s.push_back({x, probe.touching ? probe.elastic_force.norm() : 0.0});
    // From the touch, the first segment's exponent is the next one's: two samples.
    if (start.force > 0 || s.size() > 2) out = PredictImpact(s, energy, push);
    if (out.reached) break;
  }
  return out;
}

// omega^2 = K / mu at the compression the impact will reach (shared/research/implicit-model.md,
// section 2, "Adaptive substeps"), mu the mass the contact moves along its normal at its
// centre of pressure. The deepest compression follows from the energy balance
// U(d_max) = U(d) + mu u^2 / 2 + mu a (d_max - d), u the closing speed and a the closing
// acceleration the bodies' own forces give (gravity, actuators: `accelerations`), which keeps
// pressing all through the timestep. A pair pressed takes its force as a power law
// F = c d^m near its state (m = K d / F from the quadrature, 2 for a ball, 1 for a flat face),
// U = F d / (m + 1). A pair still apart is predicted to touch when its gap closes within the
// timestep under u and a (so a hop that turns over and lands inside one timestep is seen), at
// the speed sqrt(u^2 + 2 a gap); its force is sampled along the normal (ProbeImpact,
// sim/impact.h), which follows a law that stiffens as it is pressed.
int FleshContacts::ChooseSubsteps(const std::vector<SolverBody>& bodies,
                                  const std::vector<Vec3>& accelerations, int configured,
                                  int last, double dt, bool* capped) {
  *capped = false;
  int n = configured;
  double hold = 0;  // the count the stiffest current contact needs to keep omega h <= kHoldOmegaH
  for (FleshPair& p : pairs_) {
    // The softening of a pair pressed at the timestep end before (Find) holds while its flesh
    // stays pressed: at a compression d, a stiffer flesh holds (s' - s) U(d) more energy than
    // the motion gave it (a ball of k = 3.7e11 N/m^3 hopping 1 mm, softened on landing and
    // given back its stiffness in mid-contact, gained 3 % a hop). It can only soften further
    // until the pair parts; apart, it starts again from the scene's stiffness.
    p.patch = Evaluate(p, bodies, /*refresh_pieces=*/false);
    if (!p.patch.touching) p.stiffness_scale = 1;
    const SolverBody& A = bodies[static_cast<size_t>(p.a)];
    const SolverBody& B = bodies[static_cast<size_t>(p.b)];
    if (!(A.inv_mass + B.inv_mass > 0)) continue;
    // The pair as one spring along the normal at its centre of pressure: the mass the contact
    // moves there (a hit off-centre turns the bodies, and is lighter: a box's corner on a
    // cylinder's rim, judged with the bodies' reduced mass, was given too few substeps and
    // left with 16% more energy) and the closing speed of the two points there.
    const Vec3 cop = p.patch.touching ? p.patch.centre_of_pressure : p.point;
    const Vec3 ra = cop - A.x, rb = cop - B.x;
    const double mu = EffectiveMass(A, ra, B, rb, p.normal);
    if (!(mu > 0)) continue;
    const double u = RelativeVelocity(A, ra, B, rb).dot(p.normal);  // closing speed (m/s)
    const Vec3 aA = A.inv_mass > 0 ? accelerations[static_cast<size_t>(p.a)] : Vec3::Zero();
    const Vec3 aB = B.inv_mass > 0 ? accelerations[static_cast<size_t>(p.b)] : Vec3::Zero();
    const double a = (aB - aA).dot(p.normal);  // closing acceleration (m/s^2)
    double k_max = 0;
    double law = 1;  // the power law's exponent m at the impact
    const deform::Patch& now = p.patch;
    const double d = now.depth_a + now.depth_b;
    // The power law is the elastic force's (the damping's part comes and goes with v_n).
    const double f_el = now.elastic_force.norm();
    if (f_el > 0 && now.stiffness > 0 && d > 0) {
      hold = std::max(hold, dt * std::sqrt(now.stiffness / mu) / kHoldOmegaH);
      const double m = std::clamp(now.stiffness * d / f_el, 1.0, 3.0);
      law = m;
      const double c = f_el / std::pow(d, m);
      const double U = f_el * d / (m + 1);
      // From x = 0 with the energy the state has: U(d) + the kinetic part, less the push's
      // work over d (the balance above, measured from the contact's start).
      const double E = U + 0.5 * mu * std::max(u, 0.0) * std::max(u, 0.0) - mu * a * d;
      const double d_max = std::max(d, DeepestCompression(c, m, E, mu * a));
      k_max = now.stiffness * std::pow(d_max / d, m - 1);
    } else {
      // The gap's closing over the timestep, at its largest on [0, dt]: u t + c a t^2, where
      // symplectic Euler's n substeps give c = (n + 1) / 2n, so c = 1 bounds it for a
      // pressing a (a ball hopping 3.09 mm, predicted by a t^2 / 2 to close 3.087 mm, landed
      // in that timestep on 10 substeps and left at twice its speed) and 1/2 for a braking one.
      // A turning body closes the gap elsewhere too: another corner may come down while the
      // detection's point goes up (a box rocking on the floor at 6.5 rad/s, its point there
      // leaving at 0.23 m/s 1.2 mm above, hit the floor with a corner within the timestep on
      // 10 substeps and left at 10 m/s). The closing speed is bounded by the points' speed
      // plus how fast each body's turn moves its surface, |w| R.
      auto turning = [&](const SolverBody& b, int i) {
        const double w = b.w.norm();
        return w > 0 ? w * model_.info[static_cast<size_t>(i)].bounding_radius : 0.0;
      };
      const double turn = turning(A, p.a) + turning(B, p.b);
      const double u_close = std::max(u, (B.v - A.v).dot(p.normal) + turn);
      const double t_top = a < 0 && u_close > 0 ? std::min(dt, -u_close / a) : dt;
      const double closing = u_close * t_top + (a > 0 ? 1.0 : 0.5) * a * t_top * t_top;
      // the speed at the touch, squared
      const double u2 = u_close * u_close + 2 * a * std::max(p.gap, 0.0);
      if (closing > p.gap && u2 > 0) {
        const auto& fb = model_.flesh[static_cast<size_t>(p.b)];
        double t_min = model_.flesh[static_cast<size_t>(p.a)]->flesh.thickness;
        if (fb) t_min = std::min(t_min, fb->flesh.thickness);
        const ImpactPrediction hit =
            ProbeImpact(p, bodies, {0, 0}, std::max(p.gap, 0.0), t_min, 0.5 * mu * u2, mu * a);
        k_max = hit.stiffness;
        law = std::clamp(hit.exponent, 1.0, 3.0);
      }
    }
    if (!(k_max > 0)) continue;
    const double need = std::ceil(dt * std::sqrt(k_max / mu) / kOmegaH);
    if (need > kMaxSubsteps) {
      // The stiffness kMaxSubsteps substeps can integrate. A softer flesh is pressed deeper,
      // where a power law F = s c d^m is stiffer: from U(d_max) = E, d_max grows as
      // s^(-1/(m+1)), so K(d_max) = m s c d_max^(m-1) goes as s^(2/(m+1)) and omega as
      // s^(1/(m+1)). Scaling by (n_max / need)^2, right for a flat face (m = 1), left a box's
      // edge on a cylinder's rim (m near 3) at twice the omega h it was cut to.
      *capped = true;
      n = kMaxSubsteps;
      const double s = std::pow(kMaxSubsteps / need, law + 1);
      p.stiffness_scale *= s;  // the patch is already scaled by the held softening
      ScaleStiffness(&p.patch, s);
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
    // The elastic part alone: the half-kick lag is the conservative force's; the damping's
    // (limited apart, LimitDamping) can be any size at the timestep start, and moved
    // by it a ball of beta = 449 s/m landing at 0.4 m/s left at 44 m/s.
    if (A.inv_mass > 0) {
      A.v += dt * A.inv_mass * p.patch.elastic_force;
      A.w += dt * (A.inv_inertia * p.patch.elastic_torque_a);
    }
    if (B.inv_mass > 0) {
      B.v -= dt * B.inv_mass * p.patch.elastic_force;
      B.w += dt * (B.inv_inertia * p.patch.elastic_torque_b);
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
    LimitDamping(&p.patch, (*bodies)[static_cast<size_t>(p.a)],
                     (*bodies)[static_cast<size_t>(p.b)], h);
  }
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
