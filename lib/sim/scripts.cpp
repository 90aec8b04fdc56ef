// Scripts (docs/guidance.md, "Scripts"): the finite-state graphs of the paper's conclusion
// ("a finite-state graph layer to add synchronization constraints"; the sync groups are in
// sim/sync.cpp). At every timestep boundary, once the targets are found and before the
// actuators, each script's transitions are tried against the events of the timestep, and
// the states they enter change the actuators, spawn bodies or break joints (RunScripts).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "sim/world.h"

namespace guidesim {
namespace {

// Times from the substep count are exact multiples of the substep; this keeps an event due
// at a time that is one (t = 2.0 s) from being missed by a rounding of the division.
double TimeSlack(double dt) { return 1e-9 * dt; }

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace

// --- Scripts ----------------------------------------------------------------------------------

void World::InitScripts() {
  const Model& m = compiled_.model;
  if (m.scripts.empty()) return;
  state_.script_state.assign(m.scripts.size(), -1);
  state_.script_entered.assign(m.scripts.size(), 0.0);
  state_.pairs_touching.assign(compiled_.watched_pairs.size(), 0);
  state_.above_since.assign(static_cast<size_t>(compiled_.path_dist_events), -1.0);
  state_.joints_broken.assign(m.joints.size(), 0);
  script_log_.clear();
  for (size_t s = 0; s < m.scripts.size(); ++s) {
    const int initial = m.scripts[s].initial;
    script_log_.push_back({state_.time, static_cast<int>(s), -1, initial, "start"});
    state_.script_state[s] = initial;
    state_.script_entered[s] = state_.time;
    for (const ScriptAction& a : m.scripts[s].states[static_cast<size_t>(initial)].enter) RunAction(a);
  }
  RunScripts();  // transitions that hold at t = 0 already (time: 0, say)
}

// Watched pairs (contact events) pushed by the contact solver, or with pressed flesh, in this
// substep.
void World::MarkWatchedPairs() {
  auto mark = [&](int a, int b) {
    const std::array<int, 2> pair{std::min(a, b), std::max(a, b)};
    for (size_t k = 0; k < compiled_.watched_pairs.size(); ++k) {
      if (compiled_.watched_pairs[k] == pair) pair_now_[k] = 1;
    }
  };
  for (const SolverContact& c : solver_.contacts()) {
    if (c.lambda_n > 0) mark(c.a, c.b);
  }
  for (const FleshPair& p : flesh_.pairs()) {
    if (p.patch.touching) mark(p.a, p.b);
  }
}

// path_dist events watch their body every timestep, whatever the script's state: since when
// has path_dist been above the threshold.
void World::UpdateScriptMemory() {
  const Model& m = compiled_.model;
  for (size_t s = 0; s < m.scripts.size(); ++s) {
    for (size_t st = 0; st < m.scripts[s].states.size(); ++st) {
      const std::vector<ScriptTransition>& ts = m.scripts[s].states[st].transitions;
      for (size_t k = 0; k < ts.size(); ++k) {
        const ScriptEvent& e = ts[k].when;
        if (e.kind != ScriptEvent::Kind::kPathDist) continue;
        const int slot = compiled_.event_slot[static_cast<size_t>(compiled_.first_transition[s][st]) + k];
        double& since = state_.above_since[static_cast<size_t>(slot)];
        const size_t i = static_cast<size_t>(e.actuator.body);
        const bool above = state_.bodies[i].active && state_.guidance[i].has_translation &&
                           state_.guidance[i].path_dist > e.above;
        if (!above) {
          since = -1;
        } else if (since < 0) {
          since = state_.time;
        }
      }
    }
  }
}

bool World::EventHolds(size_t script, const ScriptTransition& t, int slot) const {
  const ScriptEvent& e = t.when;
  const double slack = TimeSlack(compiled_.model.timestep);
  switch (e.kind) {
    case ScriptEvent::Kind::kKeyReached:
    case ScriptEvent::Kind::kPathEnd: {
      const size_t i = static_cast<size_t>(e.actuator.body);
      const GuidanceState& g = state_.guidance[i];
      const bool translation = e.actuator.kind == ActuatorKind::kTranslation;
      const double u = translation ? g.target_u : g.target_ru;
      if (e.kind == ScriptEvent::Kind::kKeyReached) return u >= e.key;
      const double end = translation ? CurrentPath(i)->MaxParam() : CurrentRotationPath(i)->MaxParam();
      const bool loop = translation ? CurrentPath(i)->loop() : CurrentRotationPath(i)->loop();
      return !loop && u >= end;
    }
    case ScriptEvent::Kind::kContact: {
      const size_t k = static_cast<size_t>(slot);
      return pair_now_[k] && !state_.pairs_touching[k];
    }
    case ScriptEvent::Kind::kTime:
      return state_.time >= e.seconds - slack;
    case ScriptEvent::Kind::kAfter: {
      // Never in the timestep the state was entered (time and entry are the same number
      // then), however small the delay: the slack must not make a tiny delay fire at once.
      const double elapsed = state_.time - state_.script_entered[script];
      return elapsed > 0 && elapsed >= e.seconds - slack;
    }
    case ScriptEvent::Kind::kPathDist: {
      const double since = state_.above_since[static_cast<size_t>(slot)];
      return since >= 0 && state_.time - since >= e.seconds - slack;
    }
  }
  return false;
}

namespace {

std::string DescribeEvent(const Model& m, const ScriptEvent& e) {
  auto body = [&](int i) { return m.bodies[static_cast<size_t>(i)].name; };
  const std::string actuator =
      e.actuator.kind == ActuatorKind::kRotation ? " rotation" : "";
  switch (e.kind) {
    case ScriptEvent::Kind::kKeyReached:
      return "key_reached " + body(e.actuator.body) + actuator + " " + std::to_string(e.key);
    case ScriptEvent::Kind::kPathEnd:
      return "path_end " + body(e.actuator.body) + actuator;
    case ScriptEvent::Kind::kContact:
      return "contact " + body(e.bodies[0]) + " " + body(e.bodies[1]);
    case ScriptEvent::Kind::kTime:
      return "time " + Num(e.seconds);
    case ScriptEvent::Kind::kAfter:
      return "after " + Num(e.seconds);
    case ScriptEvent::Kind::kPathDist:
      return "path_dist " + body(e.actuator.body) + " above " + Num(e.above) + " for " +
             Num(e.seconds);
  }
  return "";
}

}  // namespace

// Each script in file order: the first transition of its state whose event holds enters the
// state it leads to (its actions, in order), whose transitions are tried at once, and so on.
// The reader refuses cycles of transitions without an `after` delay, and an `after` cannot
// hold in the timestep its state is entered (EventHolds), so a chain enters each state at most
// once; the bound is only a guard.
void World::RunScripts() {
  const Model& m = compiled_.model;
  if (m.scripts.empty()) return;
  UpdateScriptMemory();
  for (size_t s = 0; s < m.scripts.size(); ++s) {
    const Script& script = m.scripts[s];
    for (size_t chain = 0; chain <= script.states.size(); ++chain) {
      const size_t current = static_cast<size_t>(state_.script_state[s]);
      const ScriptStateDef& st = script.states[current];
      const ScriptTransition* fired = nullptr;
      for (size_t k = 0; k < st.transitions.size() && !fired; ++k) {
        const int slot =
            compiled_.event_slot[static_cast<size_t>(compiled_.first_transition[s][current]) + k];
        if (EventHolds(s, st.transitions[k], slot)) fired = &st.transitions[k];
      }
      if (!fired) break;
      script_log_.push_back({state_.time, static_cast<int>(s), static_cast<int>(current),
                             fired->to, DescribeEvent(m, fired->when)});
      state_.script_state[s] = fired->to;
      state_.script_entered[s] = state_.time;
      for (const ScriptAction& a : script.states[static_cast<size_t>(fired->to)].enter) RunAction(a);
    }
  }
  state_.pairs_touching = pair_now_;
}

// An action of a state entered: it changes the State, and the body it changes gets its
// targets again at this boundary (World::Guide), so the forces of the next timestep follow it.
void World::RunAction(const ScriptAction& a) {
  const size_t i = static_cast<size_t>(a.actuator.body);
  if (a.kind == ScriptAction::Kind::kSpawn) {
    retarget_[static_cast<size_t>(a.body)] = 1;
  } else if (a.kind != ScriptAction::Kind::kBreakJoint) {
    retarget_[i] = 1;
  }
  const bool translation = a.actuator.kind == ActuatorKind::kTranslation;
  switch (a.kind) {
    case ScriptAction::Kind::kSetPath: {
      GuidanceState& g = state_.guidance[i];
      if (translation) {
        // The new path's target starts at its first key: the body is pulled there, then
        // guided along (a body far from it waits for nothing: its target waits for it).
        g.path_slot = a.slot;
        g.target_u = 0;
        g.translation_settled = false;
        if (!group_prev_.empty()) group_prev_[2 * i] = 0;  // a sync group holds it from 0
        const RotationActuator* ra = compiled_.model.bodies[i].rotation_actuator
                                         ? &*compiled_.model.bodies[i].rotation_actuator
                                         : nullptr;
        if (ra && ra->face_path) {
          g.target_ru = 0;  // it heads along the new path
          if (!group_prev_.empty()) group_prev_[2 * i + 1] = 0;
        }
      } else {
        g.rotation_path_slot = a.slot;
        g.target_ru = 0;
        g.rotation_settled = false;
        if (!group_prev_.empty()) group_prev_[2 * i + 1] = 0;
      }
      break;
    }
    case ScriptAction::Kind::kSet: {
      GuidanceState& g = state_.guidance[i];
      if (translation) {
        if (a.limit) g.max_force = *a.limit;
        if (a.basic) g.basic_distance = *a.basic;
      } else {
        if (a.limit) g.max_torque = *a.limit;
        if (a.basic) g.basic_angle = *a.basic;
      }
      break;
    }
    case ScriptAction::Kind::kEnable:
    case ScriptAction::Kind::kDisable: {
      const bool on = a.kind == ScriptAction::Kind::kEnable;
      (translation ? state_.guidance[i].translation_on : state_.guidance[i].rotation_on) = on;
      break;
    }
    case ScriptAction::Kind::kSpawn:
      // At the pose and velocity the file gives (an inactive body never moves).
      state_.bodies[static_cast<size_t>(a.body)].active = true;
      break;
    case ScriptAction::Kind::kBreakJoint: {
      const size_t j = static_cast<size_t>(a.joint);
      if (state_.joints_broken[j]) break;
      state_.joints_broken[j] = 1;
      state_.joint_impulses[j] = JointImpulse{};
      const std::array<int, 2>& b = compiled_.model.joints[j].bodies;
      query_.restored.push_back({std::min(b[0], b[1]), std::max(b[0], b[1])});
      break;
    }
  }
}

std::string World::DescribeTransition(const ScriptLogEntry& e) const {
  const Script& script = compiled_.model.scripts[static_cast<size_t>(e.script)];
  const std::string to = script.states[static_cast<size_t>(e.to)].name;
  if (e.from < 0) return "t = " + Num(e.time) + " s: script " + script.name + " starts in " + to;
  return "t = " + Num(e.time) + " s: script " + script.name + ": " +
         script.states[static_cast<size_t>(e.from)].name + " -> " + to + " (" + e.event + ")";
}

}  // namespace guidesim
