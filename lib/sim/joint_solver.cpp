#include "sim/joint_solver.h"

#include "sim/soft.h"
#include "sim/solver_body.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>

// Joints in the soft step (Box2D v3's joints, brought to 3D). Per joint and per sweep, in this
// order (the point last, as the constraint that matters most):
//   limits     hinge lower/upper limit, ball swing cone: unilateral angular constraints,
//              speculative like contacts (a gap may close within the substep, no more);
//   angular    hinge: the two rotations off the axis; fixed: all three rotations;
//   block      the bilateral rows solved together: the point (the anchors coincide, 3 rows)
//              with the hinge's 2 rows off its axis or the fixed joint's 3 rotations — one
//              block, so a joint under a lever-arm load yields with its true effective mass.
// Position errors are corrected by a soft constraint (Box2D's b2MakeSoft) of kJointHertz,
// at most a quarter of the substep rate, damping ratio kJointDampingRatio, in the biased
// sweeps (three per substep, with the contacts), pushing back at most kJointMaxPushSpeed and
// kJointMaxPushTurn; the relax sweep solves the velocities rigidly with no bias. Accumulated impulses
// are kept in world axes and warm-start the next substep.
//
// Momentum: every impulse is applied equal and opposite. The point impulse acts on both
// bodies at one world point (the midpoint of the two anchors), and angular impulses are pure
// couples, so the total linear and angular momentum are unchanged up to round-off.

namespace guidesim {
namespace {

// Box2D's joint softness is twice its contact stiffness, within its quarter-substep cap;
// 240 Hz (half the substep rate) made the fixed joint under a bending load unstable.
constexpr double kJointHertz = 120;        // stiffness of the position correction (Hz)
constexpr double kJointHertzCap = 0.25;    // ... at most this times the substep rate
constexpr double kJointDampingRatio = 2;   // its damping ratio (Box2D's default)
// The fastest the correction pushes a stretched joint back (as a contact's max_push_speed;
// BEPU's joints bound theirs the same way): its point by 3 m/s, its rotations by 3 rad/s, so
// about 2 cm or 1.3 degrees of error before the bound binds. Unbounded, a joint stretched by a
// violent impact was pulled back faster than the impact had stretched it: a hinge between a
// 0.116 kg capsule and a 1.11 kg box, its anchor 2 m from the capsule, gained 17% of the
// scene's energy when the capsule hit the floor (tests/sim/physics_fuzz_cases/seed_9130.yaml).
constexpr double kJointMaxPushSpeed = 3;   // (unit: m/s)
constexpr double kJointMaxPushTurn = 3;    // (unit: rad/s)
// Joints are frictionless: a body's `damping` (air drag) is what brings a chain to rest
// (docs/physics.md, Joints).


const Mat3& InvInertia(const SolverBody& b) {
  static const Mat3 zero = Mat3::Zero();
  return b.inv_mass > 0 ? b.inv_inertia : zero;
}

}  // namespace

struct JointSolver::Joint {
  JointType type = JointType::kHinge;
  size_t a = 0, b = 0;                   // parent, child
  Vec3 anchor_a{0, 0, 0}, anchor_b{0, 0, 0};  // body frames, from the centre of mass (m)
  Vec3 axis_a{0, 1, 0}, axis_b{0, 1, 0};      // hinge axis in each body frame (unit)
  Vec3 swing_a{0, 1, 0}, swing_b{0, 1, 0};    // ball cone reference axis in each body frame
  Quat rel0 = Quat::Identity();          // conj(q_a) q_b at t = 0
  bool has_limits = false;
  double lower = 0, upper = 0;           // hinge limits (rad)
  bool has_cone = false;
  double cone = 0;                       // ball swing limit (rad)
};

namespace {

// Hinge angle of the child about the axis relative to the parent, 0 at t = 0: the twist
// about the axis of the relative rotation d = conj(q_a) q_b conj(rel0) (parent frame).
template <typename J>
double AngleOf(const J& j, const SolverBody& A, const SolverBody& B) {
  Quat d = (A.q.conjugate() * B.q) * j.rel0.conjugate();
  if (d.w() < 0) d.coeffs() = -d.coeffs();
  return 2 * std::atan2(d.vec().dot(j.axis_a), d.w());
}

// The ball's swing: angle between the two reference axes and the unit direction u about
// which the child turning (relative to the parent) closes it. Returns false when undefined.
template <typename J>
bool SwingOf(const J& j, const SolverBody& A, const SolverBody& B, double* angle, Vec3* u) {
  const Vec3 sa = A.q * j.swing_a, sb = B.q * j.swing_b;
  *angle = std::acos(std::clamp(sa.dot(sb), -1.0, 1.0));
  Vec3 n = sa.cross(sb);  // the child turning about n opens the swing
  const double len = n.norm();
  if (len < 1e-12) {
    if (*angle < 1.0) return false;  // aligned: no swing, no direction
    Vec3 t2;
    Perpendiculars(sa, &n, &t2);     // opposite: any perpendicular
  } else {
    n /= len;
  }
  *u = -n;
  return true;
}

// The impulse a unilateral row of effective mass 1/k adds this sweep, with its accumulated
// lambda kept >= 0: speculative (bias C/h) while C > 0, soft (bias_rate C, at most
// kJointMaxPushTurn) when violated and use_bias. Updates *lambda; returns the impulse to apply.
double UnilateralStep(double cdot, double C, double k, double h, bool use_bias,
                      const Softness& soft, double* lambda) {
  double bias = 0, mass_scale = 1, impulse_scale = 0;
  if (C > 0) {
    bias = C / h;
  } else if (use_bias) {
    bias = std::max(soft.bias_rate * C, -kJointMaxPushTurn);
    mass_scale = soft.mass_scale;
    impulse_scale = soft.impulse_scale;
  }
  const double d = -mass_scale * (cdot + bias) / k - impulse_scale * *lambda;
  const double next = std::max(*lambda + d, 0.0);
  const double applied = next - *lambda;
  *lambda = next;
  return applied;
}

// An angular limit row (the ball's cone, the hinge's limits) solved through the joint's
// point: a swing impulse lambda u (a couple)
// comes with the point impulse lambda p, p = -K_pp^-1 K_pc, that leaves the anchors' relative
// velocity as it was, so the row acts with the effective mass of the swing of a body held at
// the anchor, the Schur complement 1 / k, k = K_cc + K_pc . p (block elimination of the
// point rows, K as in SolveBlock; K_pc = -(Sa Ia + Sb Ib) u, K_cc = u . (Ia + Ib) u). Solved
// as a couple alone, the row saw only the child's inertia about its own centre: for a small
// ball on a tether, next to nothing against its m L^2 about the anchor, so each sweep's couple
// mostly spun the ball about itself, the point row that followed swung it on, and a 100
// degree cone let a 5 cm ball 1 m out swing to 104.6 degrees at 3 m/s, and a 50 degree hinge
// limit let it turn to 54.6 degrees. The warm start applies the accumulated impulse the same
// way, couple and point impulse together.
struct LimitRow {
  Vec3 ra{0, 0, 0}, rb{0, 0, 0};  // the anchors' midpoint from each centre of mass (m)
  Vec3 p{0, 0, 0};                // point impulse per unit swing impulse (1/m)
  double k = 0;                   // 1 / effective mass of the swing (1/(kg m^2))
};

template <typename J>
bool MakeLimitRow(const J& j, const SolverBody& A, const SolverBody& B, const Vec3& u,
                 LimitRow* row) {
  const Mat3 Ia = InvInertia(A), Ib = InvInertia(B);
  const Vec3 mid = 0.5 * ((A.x + A.q * j.anchor_a) + (B.x + B.q * j.anchor_b));
  row->ra = mid - A.x;
  row->rb = mid - B.x;
  const Mat3 Sa = Skew(row->ra), Sb = Skew(row->rb);
  const double m = (A.inv_mass > 0 ? A.inv_mass : 0) + (B.inv_mass > 0 ? B.inv_mass : 0);
  const Mat3 Kpp = m * Mat3::Identity() - Sa * Ia * Sa - Sb * Ib * Sb;
  const Vec3 Kpc = -(Sa * Ia + Sb * Ib) * u;
  const double Kcc = u.dot((Ia + Ib) * u);
  if (Kcc <= 0) return false;
  row->p.setZero();
  if (Kpc.squaredNorm() > 0) {
    const Eigen::LDLT<Mat3> ldlt(Kpp);
    if (ldlt.info() == Eigen::Success && (ldlt.vectorD().array() > 0).all()) {
      row->p = -ldlt.solve(Kpc);
    }
  }
  row->k = Kcc + Kpc.dot(row->p);
  return row->k > 1e-12 * Kcc;
}

// The swing impulse `lambda` u with its point impulse (LimitRow).
void ApplyLimitImpulse(SolverBody& A, SolverBody& B, const Vec3& u, const LimitRow& row,
                      double lambda) {
  ApplyAngularImpulse(A, B, lambda * u);
  ApplyImpulse(A, row.ra, B, row.rb, lambda * row.p);
}

// A limit row C >= 0 (cone - swing, angle - lower, upper - angle) with dC/dt = u . (w_b - w_a):
// speculative while C > 0, soft when violated and use_bias (UnilateralStep), with the swing's
// effective mass through the point.
template <typename J>
void SolveLimit(const J& j, SolverBody& A, SolverBody& B, const Vec3& u, double C, double h,
               bool use_bias, const Softness& soft, double* lambda) {
  LimitRow row;
  if (!MakeLimitRow(j, A, B, u, &row)) return;
  const double applied = UnilateralStep(u.dot(B.w - A.w), C, row.k, h, use_bias, soft, lambda);
  if (applied != 0) ApplyLimitImpulse(A, B, u, row, applied);
}

// The bilateral rows of joint j solved together: the point (the anchors coincide; the impulse
// acts at their midpoint on both bodies) and N angular rows (N = 2: the hinge's rotations off
// its axis, N = 3: the fixed joint's rotation off its initial relative orientation).
// K = J M^-1 J^T, d = -mass_scale K^-1 (Cdot + bias_rate C) - impulse_scale lambda.
template <int N, typename J>
void SolveBlock(const J& j, JointImpulse& imp, SolverBody& A, SolverBody& B, bool use_bias,
                double bias_rate, double mass_scale, double impulse_scale) {
  constexpr int R = 3 + N;
  const Mat3 Ia = InvInertia(A), Ib = InvInertia(B);
  const Vec3 pa = A.x + A.q * j.anchor_a, pb = B.x + B.q * j.anchor_b;
  const Vec3 p = 0.5 * (pa + pb);
  const Vec3 ra = p - A.x, rb = p - B.x;
  const Mat3 Sa = Skew(ra), Sb = Skew(rb);
  const double m = (A.inv_mass > 0 ? A.inv_mass : 0) + (B.inv_mass > 0 ? B.inv_mass : 0);

  Eigen::Matrix<double, 3, N> U;  // angular row directions (world)
  Eigen::Matrix<double, N, 1> Cang;
  Vec3 axis{0, 0, 0};
  if constexpr (N == 2) {
    axis = A.q * j.axis_a;
    const Vec3 e = axis.cross(B.q * j.axis_b);  // the child's rotation off the axis (rad)
    Vec3 t1, t2;
    Perpendiculars(axis, &t1, &t2);
    U.col(0) = t1;
    U.col(1) = t2;
    Cang = U.transpose() * e;
  } else if constexpr (N == 3) {
    Quat err = B.q * (A.q * j.rel0).conjugate();  // the child's rotation off its pose
    if (err.w() < 0) err.coeffs() = -err.coeffs();
    U = Mat3::Identity();
    Cang = 2 * err.vec();
  }

  Eigen::Matrix<double, R, R> K;
  K.template topLeftCorner<3, 3>() = m * Mat3::Identity() - Sa * Ia * Sa - Sb * Ib * Sb;
  if constexpr (N > 0) {
    const Eigen::Matrix<double, N, 3> Kal = U.transpose() * (Ia * Sa + Ib * Sb);
    K.template bottomLeftCorner<N, 3>() = Kal;
    K.template topRightCorner<3, N>() = Kal.transpose();
    K.template bottomRightCorner<N, N>() = U.transpose() * (Ia + Ib) * U;
  }
  const Eigen::LDLT<Eigen::Matrix<double, R, R>> ldlt(K);
  if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().array() > 0).all()) return;

  Eigen::Matrix<double, R, 1> cdot, C, lambda;
  cdot.template head<3>() = (B.v + B.w.cross(rb)) - (A.v + A.w.cross(ra));
  C.template head<3>() = pb - pa;
  lambda.template head<3>() = imp.linear;
  if constexpr (N > 0) {
    cdot.template tail<N>() = U.transpose() * (B.w - A.w);
    C.template tail<N>() = Cang;
    lambda.template tail<N>() = U.transpose() * imp.angular;
  }
  Eigen::Matrix<double, R, 1> bias = bias_rate * C;  // the correction, bounded (kJointMaxPush*)
  const double push = bias.template head<3>().norm();
  if (push > kJointMaxPushSpeed) bias.template head<3>() *= kJointMaxPushSpeed / push;
  if constexpr (N > 0) {
    const double turn = bias.template tail<N>().norm();
    if (turn > kJointMaxPushTurn) bias.template tail<N>() *= kJointMaxPushTurn / turn;
  }
  const Eigen::Matrix<double, R, 1> d =
      -mass_scale * ldlt.solve(cdot + bias) - impulse_scale * lambda;
  imp.linear += d.template head<3>();
  ApplyImpulse(A, ra, B, rb, d.template head<3>());
  if constexpr (N > 0) {
    const Vec3 before = imp.angular;
    imp.angular = U * (lambda.template tail<N>() + d.template tail<N>());
    // What the bodies have received so far: for a hinge, the warm start (at the pose of the
    // biased sweep) applied only the part perpendicular to the axis.
    const Vec3 received =
        (N == 2 && use_bias) ? Vec3(before - axis * axis.dot(before)) : before;
    ApplyAngularImpulse(A, B, imp.angular - received);
  }
}


}  // namespace

JointSolver::JointSolver(const Model& model, const std::vector<SolverBody>& bodies) {
  joints_.reserve(model.joints.size());
  for (const guidesim::Joint& mj : model.joints) {
    Joint j;
    j.type = mj.type;
    j.a = static_cast<size_t>(mj.bodies[0]);
    j.b = static_cast<size_t>(mj.bodies[1]);
    const SolverBody& A = bodies[j.a];
    const SolverBody& B = bodies[j.b];
    // A fixed joint without an anchor holds at the child's origin.
    const Vec3 anchor = mj.anchor ? *mj.anchor : model.bodies[j.b].position;
    j.anchor_a = A.q.conjugate() * (anchor - A.x);
    j.anchor_b = B.q.conjugate() * (anchor - B.x);
    j.rel0 = (A.q.conjugate() * B.q).normalized();
    if (mj.type == JointType::kHinge) {
      Vec3 axis = mj.axis ? *mj.axis : Vec3::UnitY();
      axis.normalize();
      j.axis_a = A.q.conjugate() * axis;
      j.axis_b = B.q.conjugate() * axis;
      if (mj.limits) {
        j.has_limits = true;
        j.lower = (*mj.limits)[0];
        j.upper = (*mj.limits)[1];
      }
    }
    if (mj.type == JointType::kBall) {
      // The swing axis: from the anchor to the child's centre of mass at t = 0, or the
      // child's local Y when the centre of mass is at the anchor.
      const Vec3 d = B.x - anchor;
      const Vec3 swing = d.norm() > 1e-9 ? Vec3(d.normalized()) : Vec3(B.q * Vec3::UnitY());
      j.swing_a = A.q.conjugate() * swing;
      j.swing_b = B.q.conjugate() * swing;
      if (mj.cone) {
        j.has_cone = true;
        j.cone = *mj.cone;
      }
    }
    joints_.push_back(j);
  }
}

JointSolver::~JointSolver() = default;
JointSolver::JointSolver(JointSolver&&) noexcept = default;
JointSolver& JointSolver::operator=(JointSolver&&) noexcept = default;

bool JointSolver::empty() const { return joints_.empty(); }
size_t JointSolver::size() const { return joints_.size(); }

void JointSolver::WarmStart(std::vector<SolverBody>* bodies,
                            const std::vector<JointImpulse>& impulses,
                            const std::vector<char>& broken) const {
  for (size_t k = 0; k < joints_.size(); ++k) {
    if (!broken.empty() && broken[k]) continue;
    const Joint& j = joints_[k];
    const JointImpulse& imp = impulses[k];
    SolverBody& A = (*bodies)[j.a];
    SolverBody& B = (*bodies)[j.b];
    if (A.inv_mass == 0 && B.inv_mass == 0) continue;
    Vec3 L = imp.angular;
    if (j.type == JointType::kHinge) {
      const Vec3 axis = A.q * j.axis_a;
      L -= axis * axis.dot(L);  // the alignment impulse is perpendicular to the axis
      LimitRow row;  // the limits' impulses, through the point as they were solved
      const double limit = imp.lower_impulse - imp.upper_impulse;
      if (limit != 0 && MakeLimitRow(j, A, B, axis, &row)) ApplyLimitImpulse(A, B, axis, row, limit);
    }
    if (j.type == JointType::kBall && imp.cone_impulse != 0) {
      double angle;
      Vec3 u;
      LimitRow row;
      if (SwingOf(j, A, B, &angle, &u) && MakeLimitRow(j, A, B, u, &row)) {
        ApplyLimitImpulse(A, B, u, row, imp.cone_impulse);
      }
    }
    if (L.squaredNorm() != 0) ApplyAngularImpulse(A, B, L);
    if (imp.linear.squaredNorm() != 0) {
      const Vec3 p = 0.5 * ((A.x + A.q * j.anchor_a) + (B.x + B.q * j.anchor_b));
      ApplyImpulse(A, p - A.x, B, p - B.x, imp.linear);
    }
  }
}

void JointSolver::Solve(std::vector<SolverBody>* bodies, double h, bool use_bias,
                        std::vector<JointImpulse>* impulses, const std::vector<char>& broken) const {
  const Softness soft = MakeSoft(std::min(kJointHertz, kJointHertzCap / h), kJointDampingRatio, h);
  for (size_t k = 0; k < joints_.size(); ++k) {
    const Joint& j = joints_[k];
    JointImpulse& imp = (*impulses)[k];
    SolverBody& A = (*bodies)[j.a];
    SolverBody& B = (*bodies)[j.b];
    if ((A.inv_mass == 0 && B.inv_mass == 0) || (!broken.empty() && broken[k])) {
      imp.linear.setZero();
      imp.angular.setZero();
      imp.lower_impulse = imp.upper_impulse = imp.cone_impulse = 0;
      continue;
    }
    const double bias_rate = use_bias ? soft.bias_rate : 0.0;
    const double mass_scale = use_bias ? soft.mass_scale : 1.0;
    const double impulse_scale = use_bias ? soft.impulse_scale : 0.0;

    // Limits.
    if (j.type == JointType::kHinge && j.has_limits) {
      const Vec3 axis = A.q * j.axis_a;
      const double angle = AngleOf(j, A, B);
      SolveLimit(j, A, B, axis, angle - j.lower, h, use_bias, soft, &imp.lower_impulse);
      SolveLimit(j, A, B, -axis, j.upper - angle, h, use_bias, soft, &imp.upper_impulse);
    }
    if (j.type == JointType::kBall && j.has_cone) {
      double angle;
      Vec3 u;
      if (SwingOf(j, A, B, &angle, &u)) {
        SolveLimit(j, A, B, u, j.cone - angle, h, use_bias, soft, &imp.cone_impulse);
      } else {
        imp.cone_impulse = 0;
      }
    }

    // The joint's bilateral rows in one block: the point (3 rows), plus the hinge's two
    // rotations off its axis or the fixed joint's three rotations.
    switch (j.type) {
      case JointType::kBall: SolveBlock<0>(j, imp, A, B, use_bias, bias_rate, mass_scale,
                                           impulse_scale); break;
      case JointType::kHinge: SolveBlock<2>(j, imp, A, B, use_bias, bias_rate, mass_scale,
                                            impulse_scale); break;
      case JointType::kFixed: SolveBlock<3>(j, imp, A, B, use_bias, bias_rate, mass_scale,
                                            impulse_scale); break;
    }
  }
}

double JointSolver::AnchorSeparation(const std::vector<SolverBody>& bodies, size_t j) const {
  const Joint& jt = joints_[j];
  const SolverBody& A = bodies[jt.a];
  const SolverBody& B = bodies[jt.b];
  return ((B.x + B.q * jt.anchor_b) - (A.x + A.q * jt.anchor_a)).norm();
}

double JointSolver::HingeAngle(const std::vector<SolverBody>& bodies, size_t j) const {
  const Joint& jt = joints_[j];
  if (jt.type != JointType::kHinge) return 0;
  return AngleOf(jt, bodies[jt.a], bodies[jt.b]);
}

}  // namespace guidesim
