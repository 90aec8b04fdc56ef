#include "sim/state_io.h"

#include <cmath>

#include "core/bytes.h"
#include "sim/compiled_model.h"

namespace guidesim {
namespace {

constexpr std::uint32_t kStateMagic = 0x54534D47;  // "GMST"
constexpr size_t kMaxFailureBytes = 4096;

void Put(ByteWriter& w, const Vec3& v) {
  w.F64(v.x());
  w.F64(v.y());
  w.F64(v.z());
}
void Put(ByteWriter& w, const Quat& q) {
  w.F64(q.w());
  w.F64(q.x());
  w.F64(q.y());
  w.F64(q.z());
}
Vec3 GetVec(ByteReader& r) {
  const double x = r.F64(), y = r.F64(), z = r.F64();
  return {x, y, z};
}
Quat GetQuat(ByteReader& r) {
  const double w = r.F64(), x = r.F64(), y = r.F64(), z = r.F64();
  return Quat(w, x, y, z);
}

}  // namespace

void EncodeState(const State& s, std::string* out) {
  ByteWriter w(out);
  w.U32(kStateMagic);
  w.U32(kStateFormatVersion);
  w.I64(s.substep);
  w.I64(s.step);
  w.F64(s.time);
  w.U64(s.bodies.size());
  for (const BodyState& b : s.bodies) {
    Put(w, b.x);
    Put(w, b.q);
    Put(w, b.v);
    Put(w, b.w);
    w.Bool(b.active);
  }
  w.U64(s.guidance.size());
  for (const GuidanceState& g : s.guidance) {
    w.Bool(g.has_translation);
    w.Bool(g.has_rotation);
    w.F64(g.target_u);
    Put(w, g.target);
    w.F64(g.path_dist);
    Put(w, g.force);
    w.Bool(g.force_saturated);
    Put(w, g.external_force);
    Put(w, g.predicted_x);
    w.Bool(g.translation_settled);
    w.F64(g.target_ru);
    Put(w, g.target_q);
    w.F64(g.rot_err);
    Put(w, g.torque);
    w.Bool(g.torque_saturated);
    Put(w, g.external_torque);
    Put(w, g.predicted_q);
    w.Bool(g.rotation_settled);
    w.Bool(g.predicted);
  }
  w.U64(s.contact_impulses.size());
  for (const ContactImpulse& c : s.contact_impulses) {
    w.U32(static_cast<std::uint32_t>(c.a));
    w.U32(static_cast<std::uint32_t>(c.b));
    Put(w, c.n);
    Put(w, c.ca_local);
    Put(w, c.cb_local);
    w.F64(c.lambda_n);
    Put(w, c.lambda_t);
  }
  w.U64(s.joint_impulses.size());
  for (const JointImpulse& j : s.joint_impulses) {
    Put(w, j.linear);
    Put(w, j.angular);
    w.F64(j.lower_impulse);
    w.F64(j.upper_impulse);
    w.F64(j.cone_impulse);
  }
  w.I64(s.contacts_max);
  w.I64(s.substeps_last);
  w.String(s.failure);
  // The scripts' part, only when the scene has scripts (the state of a scene without stays
  // byte for byte what it was before scripts existed).
  if (s.script_state.empty()) return;
  for (const GuidanceState& g : s.guidance) {
    w.Bool(g.translation_on);
    w.Bool(g.rotation_on);
    w.F64(g.max_force);
    w.F64(g.basic_distance);
    w.F64(g.max_torque);
    w.F64(g.basic_angle);
    w.I64(g.path_slot);
    w.I64(g.rotation_path_slot);
  }
  w.U64(s.script_state.size());
  for (size_t k = 0; k < s.script_state.size(); ++k) {
    w.I64(s.script_state[k]);
    w.F64(s.script_entered[k]);
  }
  w.U64(s.pairs_touching.size());
  for (char c : s.pairs_touching) w.Bool(c != 0);
  w.U64(s.above_since.size());
  for (double t : s.above_since) w.F64(t);
  w.U64(s.joints_broken.size());
  for (char c : s.joints_broken) w.Bool(c != 0);
}

std::string EncodeState(const State& state) {
  std::string out;
  EncodeState(state, &out);
  return out;
}

Status DecodeState(std::string_view bytes, const Model& model, State* out) {
  ByteReader r(bytes);
  State s;
  if (r.U32() != kStateMagic || !r.ok()) return Status::Error("not a guidesim simulation state");
  if (const std::uint32_t v = r.U32(); v != kStateFormatVersion) {
    return Status::Error("simulation state of format version " + std::to_string(v) +
                         ", this guidesim reads version " + std::to_string(kStateFormatVersion));
  }
  s.substep = r.I64();
  s.step = r.I64();
  s.time = r.F64();
  const size_t n = model.bodies.size();
  auto count_error = [&](const char* what, size_t found, size_t expected) {
    return Status::Error("simulation state has " + std::to_string(found) + " " + what +
                         ", the scene " + std::to_string(expected));
  };
  // 13 doubles and a flag per body: 105 bytes.
  if (const size_t k = r.Count(105); !r.ok() || k != n) return count_error("bodies", k, n);
  s.bodies.resize(n);
  for (BodyState& b : s.bodies) {
    b.x = GetVec(r);
    b.q = GetQuat(r);
    b.v = GetVec(r);
    b.w = GetVec(r);
    b.active = r.Bool();
  }
  if (const size_t k = r.Count(8); !r.ok() || k != n) return count_error("guidance records", k, n);
  s.guidance.resize(n);
  for (GuidanceState& g : s.guidance) {
    g.has_translation = r.Bool();
    g.has_rotation = r.Bool();
    g.target_u = r.F64();
    g.target = GetVec(r);
    g.path_dist = r.F64();
    g.force = GetVec(r);
    g.force_saturated = r.Bool();
    g.external_force = GetVec(r);
    g.predicted_x = GetVec(r);
    g.translation_settled = r.Bool();
    g.target_ru = r.F64();
    g.target_q = GetQuat(r);
    g.rot_err = r.F64();
    g.torque = GetVec(r);
    g.torque_saturated = r.Bool();
    g.external_torque = GetVec(r);
    g.predicted_q = GetQuat(r);
    g.rotation_settled = r.Bool();
    g.predicted = r.Bool();
  }
  // 2 indices and 13 doubles per contact: 112 bytes.
  s.contact_impulses.resize(r.Count(112));
  for (ContactImpulse& c : s.contact_impulses) {
    c.a = static_cast<int>(r.U32());
    c.b = static_cast<int>(r.U32());
    c.n = GetVec(r);
    c.ca_local = GetVec(r);
    c.cb_local = GetVec(r);
    c.lambda_n = r.F64();
    c.lambda_t = GetVec(r);
    if (c.a < 0 || c.b < 0 || static_cast<size_t>(c.a) >= n || static_cast<size_t>(c.b) >= n) {
      r.Fail();
    }
  }
  const size_t joints = model.joints.size();
  if (const size_t k = r.Count(72); !r.ok() || k != joints) return count_error("joints", k, joints);
  s.joint_impulses.resize(joints);
  for (JointImpulse& j : s.joint_impulses) {
    j.linear = GetVec(r);
    j.angular = GetVec(r);
    j.lower_impulse = r.F64();
    j.upper_impulse = r.F64();
    j.cone_impulse = r.F64();
  }
  s.contacts_max = static_cast<int>(r.I64());
  const std::int64_t substeps_last = r.I64();
  s.failure = r.String(kMaxFailureBytes);
  if (model.scripts.empty()) {
    for (size_t i = 0; i < n; ++i) ResetControls(model.bodies[i], &s.guidance[i]);
  } else {
    bool fits = true;
    auto slot_ok = [&](std::int64_t slot, int count) { return slot >= -1 && slot < count; };
    for (GuidanceState& g : s.guidance) {
      g.translation_on = r.Bool();
      g.rotation_on = r.Bool();
      g.max_force = r.F64();
      g.basic_distance = r.F64();
      g.max_torque = r.F64();
      g.basic_angle = r.F64();
      const std::int64_t p = r.I64(), rp = r.I64();
      fits = fits && slot_ok(p, model.script_path_count) && slot_ok(rp, model.script_rotation_path_count);
      g.path_slot = static_cast<int>(p);
      g.rotation_path_slot = static_cast<int>(rp);
    }
    const size_t scripts = r.Count(16);
    fits = fits && scripts == model.scripts.size();
    for (size_t k = 0; k < scripts && fits && r.ok(); ++k) {
      const std::int64_t st = r.I64();
      fits = st >= 0 && static_cast<size_t>(st) < model.scripts[k].states.size();
      s.script_state.push_back(static_cast<int>(st));
      s.script_entered.push_back(r.F64());
    }
    if (fits) {
      for (size_t k = r.Count(1); k > 0 && r.ok(); --k) s.pairs_touching.push_back(r.Bool());
      for (size_t k = r.Count(8); k > 0 && r.ok(); --k) s.above_since.push_back(r.F64());
      for (size_t k = r.Count(1); k > 0 && r.ok(); --k) s.joints_broken.push_back(r.Bool());
      fits = s.joints_broken.size() == joints && s.pairs_touching.size() == WatchedPairs(model).size() &&
             s.above_since.size() == static_cast<size_t>(PathDistEvents(model));
    }
    if (!fits && r.ok()) return Status::Error("simulation state's scripts differ from the scene's");
  }
  if (!r.ok() || !r.AtEnd()) return Status::Error("simulation state is damaged (bad length)");
  if (substeps_last < 0 || substeps_last > FleshContacts::kMaxSubsteps) {
    return Status::Error("simulation state is damaged (" + std::to_string(substeps_last) +
                         " substeps in its last timestep)");
  }
  s.substeps_last = static_cast<int>(substeps_last);
  for (size_t i = 0; i < n; ++i) {
    if (s.guidance[i].has_translation != model.bodies[i].translation.has_value() ||
        s.guidance[i].has_rotation != model.bodies[i].rotation_actuator.has_value()) {
      return Status::Error("simulation state's actuators differ from the scene's (body '" +
                           model.bodies[i].name + "')");
    }
  }
  *out = std::move(s);
  return OkStatus();
}

}  // namespace guidesim
