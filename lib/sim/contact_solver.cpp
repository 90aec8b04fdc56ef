#include "sim/contact_solver.h"

#include <algorithm>
#include <cmath>

namespace guidesim {
namespace {

constexpr double kWarmStartMatch = 0.02;  // material points this close are the same (unit: m)

// The fastest spring, as a share of the substep rate. Box2D's rule for its one sweep is a
// quarter; three sweeps converge at 0.4 (the default 200 Hz at 500 substeps per second: a
// pyramid of 20 rows stays at rest; at 0.5 it jitters at 0.06 m/s).
constexpr double kMaxHertzRate = 0.4;

// The soft step's coefficients of a contact's spring over a substep h.
Softness ContactSpring(const ContactSoftness& s, double h) {
  return MakeSoft(std::min(s.hertz, kMaxHertzRate / h), s.damping_ratio, h);
}

}  // namespace

void ContactSolver::Prepare(const std::vector<Contact>& contacts,
                            const std::vector<SolverBody>& bodies,
                            const std::vector<double>& friction,
                            const std::vector<double>& restitution,
                            const std::vector<ContactImpulse>& previous, double h,
                            const Vec3& up, const std::vector<ContactSoftness>* softness) {
  contacts_.clear();
  contacts_.reserve(contacts.size());
  const Softness rigid = ContactSpring(settings_.softness, h);
  size_t prev = 0;  // both lists are sorted by (a, b): walk them together
  for (size_t index = 0; index < contacts.size(); ++index) {
    const Contact& c = contacts[index];
    const SolverBody& A = bodies[static_cast<size_t>(c.body_a)];
    const SolverBody& B = bodies[static_cast<size_t>(c.body_b)];
    SolverContact s;
    s.a = c.body_a;
    s.b = c.body_b;
    s.n = c.normal;
    Perpendiculars(s.n, &s.t1, &s.t2);  // from n alone: the same contact, the same basis
    s.ra = c.point_a - A.x;
    s.rb = c.point_b - B.x;
    s.ca_local = A.q.conjugate() * (s.ra - c.round_a * s.n);
    s.cb_local = B.q.conjugate() * (s.rb + c.round_b * s.n);
    s.round = c.round_a + c.round_b;
    s.round_a = c.round_a;
    s.normal_mass = EffectiveMass(A, s.ra, B, s.rb, s.n);
    s.tangent_mass1 = EffectiveMass(A, s.ra, B, s.rb, s.t1);
    s.tangent_mass2 = EffectiveMass(A, s.ra, B, s.rb, s.t2);
    const size_t ia = static_cast<size_t>(c.body_a), ib = static_cast<size_t>(c.body_b);
    s.friction = std::sqrt(friction[ia] * friction[ib]);
    s.restitution = std::max(restitution[ia], restitution[ib]);
    s.soft = softness && !((*softness)[index] == settings_.softness)
                 ? ContactSpring((*softness)[index], h)
                 : rigid;
    // Warm start from the previous timestep's contact at the same material point.
    auto before = [&](const ContactImpulse& p) {
      return p.a < s.a || (p.a == s.a && p.b < s.b);
    };
    while (prev < previous.size() && before(previous[prev])) ++prev;
    for (size_t k = prev; k < previous.size() && previous[k].a == s.a && previous[k].b == s.b;
         ++k) {
      const ContactImpulse& p = previous[k];
      if ((p.ca_local - s.ca_local).norm() < kWarmStartMatch &&
          (p.cb_local - s.cb_local).norm() < kWarmStartMatch && p.n.dot(s.n) > 0.95) {
        s.lambda_n = p.lambda_n;
        s.lambda_t1 = p.lambda_t.dot(s.t1);
        s.lambda_t2 = p.lambda_t.dot(s.t2);
        break;
      }
    }
    contacts_.push_back(s);
  }
  // The sweeps' order: highest contact point first, ties in the detection's order (stable).
  heights_.resize(contacts_.size());
  for (size_t k = 0; k < contacts.size(); ++k) {
    heights_[k] = {-up.dot(0.5 * (contacts[k].point_a + contacts[k].point_b)),
                   static_cast<uint32_t>(k)};
  }
  std::sort(heights_.begin(), heights_.end());
  order_.resize(heights_.size());
  for (size_t k = 0; k < heights_.size(); ++k) order_[k] = heights_[k].second;
}

void ContactSolver::WarmStart(std::vector<SolverBody>* bodies) const {
  for (const uint32_t k : order_) {
    const SolverContact& c = contacts_[k];
    const Vec3 P = c.lambda_n * c.n + c.lambda_t1 * c.t1 + c.lambda_t2 * c.t2;
    if (P.squaredNorm() == 0) continue;
    ApplyImpulse((*bodies)[static_cast<size_t>(c.a)], c.ra, (*bodies)[static_cast<size_t>(c.b)],
                 c.rb, P);
  }
}

// The lever arms are fixed for the timestep (Box2D v3's fixed anchors): the velocity of the
// material point is taken at the arm it had at the start. That stops being the point's once a
// body turns far within the timestep (at the kMaxRotation bound a body turns 2.5 times in 10
// substeps): the velocity read there is another point's (a cube spun at the bound over the
// floor about an oblique axis was first pushed with its corners 0.21 m up; following the
// turn, 0.08 m). So once an arm has turned by more than about 41 degrees
// (|r - r0|^2 > r0^2 / 2) from where it was, the contact's arms and effective masses move to
// the material points' current places. Bodies that turn less in a timestep (under about
// 36 rad/s at dt = 0.02 s) keep the fixed arms.
void ContactSolver::FollowTurn(SolverContact& c, const SolverBody& A, const Vec3& pa,
                               const SolverBody& B, const Vec3& pb) const {
  const Vec3 ra = pa + c.round_a * c.n;
  const Vec3 rb = pb - (c.round - c.round_a) * c.n;
  if ((ra - c.ra).squaredNorm() <= 0.5 * c.ra.squaredNorm() &&
      (rb - c.rb).squaredNorm() <= 0.5 * c.rb.squaredNorm()) {
    return;
  }
  c.ra = ra;
  c.rb = rb;
  c.normal_mass = EffectiveMass(A, c.ra, B, c.rb, c.n);
  c.tangent_mass1 = EffectiveMass(A, c.ra, B, c.rb, c.t1);
  c.tangent_mass2 = EffectiveMass(A, c.ra, B, c.rb, c.t2);
}

void ContactSolver::Separations(const std::vector<SolverBody>& bodies) {
  // Each body's rotation once (a matrix turns a vector in half a quaternion's work).
  rotations_.resize(bodies.size());
  for (size_t i = 0; i < bodies.size(); ++i) rotations_[i] = bodies[i].q.toRotationMatrix();
  for (SolverContact& c : contacts_) {
    const size_t ia = static_cast<size_t>(c.a), ib = static_cast<size_t>(c.b);
    const Vec3 pa = rotations_[ia] * c.ca_local, pb = rotations_[ib] * c.cb_local;
    FollowTurn(c, bodies[ia], pa, bodies[ib], pb);
    // The separation of the two material points along the normal.
    c.separation = c.n.dot((bodies[ib].x + pb) - (bodies[ia].x + pa)) - c.round;
    c.arm_a = c.ra.cross(c.n);
    c.arm_b = c.rb.cross(c.n);
    c.spin_a = bodies[ia].inv_mass > 0 ? Vec3(bodies[ia].inv_inertia * c.arm_a) : Vec3::Zero();
    c.spin_b = bodies[ib].inv_mass > 0 ? Vec3(bodies[ib].inv_inertia * c.arm_b) : Vec3::Zero();
  }
}

void ContactSolver::Solve(std::vector<SolverBody>* bodies, double h, bool use_bias,
                          bool friction) {
  for (const uint32_t index : order_) {
    SolverContact& c = contacts_[index];
    const Softness& soft = c.soft;
    SolverBody& A = (*bodies)[static_cast<size_t>(c.a)];
    SolverBody& B = (*bodies)[static_cast<size_t>(c.b)];
    const double s = c.separation;
    double bias = 0, mass_scale = 1, impulse_scale = 0;
    const bool soft_row = s <= 0 && use_bias;
    if (s > 0) {
      bias = s / h;  // speculative: the gap may close within this substep, no more
    } else if (soft_row) {
      bias = std::max(soft.bias_rate * s, -settings_.max_push_speed);
      mass_scale = soft.mass_scale;
      impulse_scale = soft.impulse_scale;
    }
    // Non-penetration: the normal impulse stays >= 0 (it pushes, never pulls).
    const double vn = c.n.dot(B.v - A.v) + B.w.dot(c.arm_b) - A.w.dot(c.arm_a);
    const double dn = -c.normal_mass * mass_scale * (vn + bias) - impulse_scale * c.lambda_n;
    double new_n = std::max(c.lambda_n + dn, 0.0);
    if (soft_row) {
      // The rigid floor under the spring: vn >= -max(s + max_overlap, 0) / h, so the overlap
      // grows to max_overlap at most (an overlap already deeper only may not grow; the spring
      // pushes it out). It binds only under loads that would sink the spring that far, so
      // ordinary contacts take the spring's impulse, bit for bit.
      const double floor_bias = std::max(s + settings_.max_overlap, 0.0) / h;
      new_n = std::max(new_n, c.lambda_n - c.normal_mass * (vn + floor_bias));
    }
    const double applied_n = new_n - c.lambda_n;
    if (c.lambda_n == 0 && new_n > 0 && c.max_lambda_n == 0) {
      c.approach_speed = vn;  // the first substep that pushes: the impact's speed
    }
    c.lambda_n = new_n;
    c.max_lambda_n = std::max(c.max_lambda_n, new_n);
    if (applied_n != 0) {
      if (A.inv_mass > 0) {
        A.v -= (A.inv_mass * applied_n) * c.n;
        A.w -= applied_n * c.spin_a;
      }
      if (B.inv_mass > 0) {
        B.v += (B.inv_mass * applied_n) * c.n;
        B.w += applied_n * c.spin_b;
      }
    }

    // Coulomb friction, static and dynamic with one coefficient: the tangential impulse
    // removes the sliding velocity while it stays inside the cone |lambda_t| <= mu lambda_n.
    // A row that does not push, and held nothing, has a cone of radius 0: it stays at 0.
    if (!friction || (new_n == 0 && c.lambda_t1 == 0 && c.lambda_t2 == 0)) continue;
    const Vec3 dv = RelativeVelocity(A, c.ra, B, c.rb);
    double t1 = c.lambda_t1 - c.tangent_mass1 * c.t1.dot(dv);
    double t2 = c.lambda_t2 - c.tangent_mass2 * c.t2.dot(dv);
    const double limit = c.friction * c.lambda_n;
    const double len = std::sqrt(t1 * t1 + t2 * t2);  // not hypot: 12% of the step
    if (len > limit) {
      const double k = len > 0 ? limit / len : 0;
      t1 *= k;
      t2 *= k;
    }
    const Vec3 Pt = (t1 - c.lambda_t1) * c.t1 + (t2 - c.lambda_t2) * c.t2;
    c.lambda_t1 = t1;
    c.lambda_t2 = t2;
    if (Pt.squaredNorm() != 0) ApplyImpulse(A, c.ra, B, c.rb, Pt);
  }
}

void ContactSolver::Restitution(std::vector<SolverBody>* bodies) {
  for (const uint32_t k : order_) {
    SolverContact& c = contacts_[k];
    // Once per impact: the contact's first pushing substep recorded its approach speed.
    if (c.restitution == 0 || c.approach_speed > -settings_.restitution_threshold ||
        c.max_lambda_n == 0) {
      continue;
    }
    SolverBody& A = (*bodies)[static_cast<size_t>(c.a)];
    SolverBody& B = (*bodies)[static_cast<size_t>(c.b)];
    const double vn = c.n.dot(RelativeVelocity(A, c.ra, B, c.rb));
    const double dn = -c.normal_mass * (vn + c.restitution * c.approach_speed);
    const double new_n = std::max(c.lambda_n + dn, 0.0);
    const double applied = new_n - c.lambda_n;
    c.lambda_n = new_n;
    c.approach_speed = 0;  // done
    if (applied != 0) ApplyImpulse(A, c.ra, B, c.rb, applied * c.n);
  }
}

void ContactSolver::SaveImpulses(std::vector<ContactImpulse>* out) const {
  out->resize(contacts_.size());
  for (size_t k = 0; k < contacts_.size(); ++k) {
    const SolverContact& c = contacts_[k];
    ContactImpulse& p = (*out)[k];
    p.a = c.a;
    p.b = c.b;
    p.n = c.n;
    p.ca_local = c.ca_local;
    p.cb_local = c.cb_local;
    p.lambda_n = c.lambda_n;
    p.lambda_t = c.lambda_t1 * c.t1 + c.lambda_t2 * c.t2;
  }
}

int ContactSolver::ActiveCount() const {
  int n = 0;
  for (const SolverContact& c : contacts_) n += c.max_lambda_n > 0 ? 1 : 0;
  return n;
}

}  // namespace guidesim
