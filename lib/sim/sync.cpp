// Sync groups (docs/guidance.md, "Synchronisation"): what the paper's conclusion leaves as
// work in progress, "a finite-state graph layer to add synchronization constraints" between
// the actuators of one body and of several, in two parts of World::Step: these, and the
// scripts (sim/scripts.cpp). After every member's own target advance (section 3), no
// member's target may be more than the tolerance ahead of the slowest member
// (ApplySyncGroups).
#include <algorithm>
#include <cmath>
#include <limits>

#include "sim/world.h"

namespace guidesim {

// --- Sync groups ----------------------------------------------------------------------------

// Member progress p = u / rate + offset (key units of the group). The slowest member that is
// moving sets p_min; every member's target parameter is then held at or below
// rate (p_min + tolerance - offset), never below where it was (a target never goes back).
// Members whose body has not appeared, whose actuator is disabled or timed, or whose open
// path is done are left out: they hold nobody back, and nothing holds them.
void World::ApplySyncGroups() {
  for (const SyncGroup& group : compiled_.model.sync_groups) {
    auto eligible = [&](const SyncMember& m) {
      const size_t i = static_cast<size_t>(m.actuator.body);
      if (!state_.bodies[i].active) return false;
      const GuidanceState& g = state_.guidance[i];
      const Body& body = compiled_.model.bodies[i];
      // Done: where its target was before this timestep's advance (that advance may be the
      // one that reaches the end, and is held like any other).
      if (m.actuator.kind == ActuatorKind::kTranslation) {
        if (!g.has_translation || !g.translation_on || body.translation->timed_arrival) return false;
        const CardinalSpline& path = *CurrentPath(i);
        return path.loop() || group_prev_[2 * i] < path.MaxParam();
      }
      if (!g.has_rotation || !g.rotation_on || body.rotation_actuator->timed_arrival) return false;
      const QuatSpline& path = *CurrentRotationPath(i);
      return path.loop() || group_prev_[2 * i + 1] < path.MaxParam();
    };
    auto param = [&](const SyncMember& m) -> double& {
      GuidanceState& g = state_.guidance[static_cast<size_t>(m.actuator.body)];
      return m.actuator.kind == ActuatorKind::kTranslation ? g.target_u : g.target_ru;
    };
    double p_min = std::numeric_limits<double>::infinity();
    for (const SyncMember& m : group.members) {
      if (eligible(m)) p_min = std::min(p_min, param(m) / m.rate + m.offset);
    }
    if (!std::isfinite(p_min)) continue;
    for (const SyncMember& m : group.members) {
      if (!eligible(m)) continue;
      const size_t i = static_cast<size_t>(m.actuator.body);
      const bool translation = m.actuator.kind == ActuatorKind::kTranslation;
      double& u = param(m);
      const double before = group_prev_[2 * i + (translation ? 0 : 1)];
      const double limit = (p_min + group.tolerance - m.offset) * m.rate;
      const double held = std::max(before, std::min(u, limit));
      if (held == u) continue;
      u = held;
      if (translation && RotationFollowsTranslation(i)) {
        // Its rotation in step (sync: translation) follows the held target.
        FollowTranslation(i, group_prev_[2 * i + 1]);
      } else if (translation) {
        // The guided point and the path are those of this timestep's Target: path_dist stands.
        EvaluateTranslationTarget(i, GuidedPosition(i), /*nearest=*/false);
      } else {
        EvaluateRotationTarget(i);
      }
    }
  }
}

}  // namespace guidesim
