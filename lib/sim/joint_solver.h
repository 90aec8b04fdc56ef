#pragma once
// Joints (scene format: hinge, ball, fixed), the paper's articulated structures (section 2.1):
// constraints between bodies, solved inside every substep together with the contacts, in the
// same soft-step scheme (contact_solver.h) — the modern form of the paper's "displacement
// constraints" that restore the joints whatever the actuators ask (section 5.1).
#include <vector>

#include "math/types.h"
#include "scene/model.h"
#include "sim/solver_body.h"

namespace guidesim {

// The accumulated impulses of one joint (world axes; on the child, the parent gets the
// opposite). They warm-start the next substep and timestep: state (State::joint_impulses),
// not part of the compiled joint.
struct JointImpulse {
  Vec3 linear{0, 0, 0};          // point constraint (N s)
  Vec3 angular{0, 0, 0};         // hinge alignment or fixed orientation (N m s)
  double lower_impulse = 0, upper_impulse = 0, cone_impulse = 0;  // limits, >= 0 (N m s)
};

// The joints compiled from the Model: bodies, anchors, axes, reference orientations and
// limits. It holds nothing that changes: the impulses are passed in (JointImpulse, one per
// Model::joints entry).
class JointSolver {
 public:
  // The joints of `model`, set up from the bodies' poses at t = 0 (`bodies`, one per
  // Model::bodies entry): anchors and axes are stored in each body's frame, and a hinge's
  // angle (for its limits) is 0 at the initial pose, as the format says.
  JointSolver(const Model& model, const std::vector<SolverBody>& bodies);
  ~JointSolver();
  JointSolver(JointSolver&&) noexcept;
  JointSolver& operator=(JointSolver&&) noexcept;

  bool empty() const;
  size_t size() const;
  // Re-applies the accumulated impulses of the previous substep. `broken` (empty, or one
  // flag per joint: State::joints_broken) leaves out the joints a script broke.
  void WarmStart(std::vector<SolverBody>* bodies, const std::vector<JointImpulse>& impulses,
                 const std::vector<char>& broken = {}) const;
  // One sweep over the joints, accumulating into *impulses; `use_bias` corrects the position
  // error (Solve), else only velocities (Relax). Broken joints keep zero impulses.
  void Solve(std::vector<SolverBody>* bodies, double h, bool use_bias,
             std::vector<JointImpulse>* impulses, const std::vector<char>& broken = {}) const;

  // World distance between the two anchor points of joint j (unit: m).
  double AnchorSeparation(const std::vector<SolverBody>& bodies, size_t j) const;
  // Hinge j's angle: the child's rotation about the axis relative to the parent, 0 at t = 0
  // (unit: rad).
  double HingeAngle(const std::vector<SolverBody>& bodies, size_t j) const;

 private:
  // Per joint: bodies, anchors and axes in the body frames, reference orientation and
  // limits (see joint_solver.cpp).
  struct Joint;
  std::vector<Joint> joints_;
};

}  // namespace guidesim
