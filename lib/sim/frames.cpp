#include "sim/frames.h"

#include <algorithm>
#include <cmath>

#include "core/bytes.h"
#include "snapshot/sample_bytes.h"

namespace guidesim {
namespace {

// Contact points this far apart or less show as touching (speculative ones are farther).
constexpr double kShownContactSeparation = 0.005;  // (unit: m)
constexpr std::uint32_t kSamplerMagic = 0x534D5347;  // "GSMS"

}  // namespace

std::vector<BodyPose> PosesOf(const World& world, const std::vector<BodyState>& bodies) {
  std::vector<BodyPose> poses(bodies.size());
  for (size_t i = 0; i < bodies.size(); ++i) {
    poses[i].position = world.OriginPosition(i, bodies[i]);
    poses[i].rotation = bodies[i].q;
    poses[i].visible = bodies[i].active;
  }
  return poses;
}

FrameSampler::FrameSampler(World& world) : world_(world) {
  const Model& m = world.model();
  for (size_t i = 0; i < m.bodies.size(); ++i) {
    if (m.bodies[i].translation) guided_.push_back(i);
    if (m.bodies[i].translation || m.bodies[i].rotation_actuator) sampled_.push_back(i);
  }
  state_.trails.resize(guided_.size());
  if (world.state().step == 0) GatherStep();  // trails and samples start at t = 0
}

FrameSampler::FrameSampler(World& world, SamplerState state) : FrameSampler(world) {
  state_ = std::move(state);
}

// The frame origins of the guided bodies and their guidance, at a timestep boundary: the
// telemetry CSV's rows of these bodies (sim/telemetry.cpp), the same numbers.
void FrameSampler::GatherStep() {
  const State& st = world_.state();
  for (size_t k = 0; k < guided_.size(); ++k) {
    if (st.bodies[guided_[k]].active) {
      state_.trails[k].push_back(world_.OriginPosition(guided_[k]));
    }
  }
  for (size_t i : sampled_) {
    if (!st.bodies[i].active) continue;
    const GuidanceState& g = st.guidance[i];
    GuideSample& s = state_.samples.emplace_back();
    s.body = static_cast<int>(i);
    s.time = st.time;
    s.position = world_.OriginPosition(i);
    s.rotation = st.bodies[i].q;
    s.has_translation = g.has_translation;
    if (g.has_translation) {
      s.target_u = g.target_u;
      s.target = g.target;
      s.path_dist = g.path_dist;
      s.force = g.force;
      s.force_saturated = g.force_saturated;
      s.external_force = g.external_force;
    }
    s.in_contact = world_.in_contact(i);
    s.translation_off = g.has_translation && !g.translation_on;
    s.rotation_off = g.has_rotation && !g.rotation_on;
    s.has_rotation = g.has_rotation;
    if (g.has_rotation) {
      s.target_ru = g.target_ru;
      s.rot_err = g.rot_err;
      s.torque = g.torque;
      s.torque_saturated = g.torque_saturated;
    }
  }
}

void FrameSampler::MakeSnapshot(std::int64_t frame, const std::vector<BodyState>& a,
                                const std::vector<BodyState>& b, double s, FrameSnapshot* out) {
  PhaseTimer timer(profile_, Phase::kSnapshot);
  const Model& model = world_.model();
  out->frame = frame;
  out->time = model.FrameTime(static_cast<int>(frame));
  out->poses = PosesOf(world_, a);
  if (s > 0) {
    const std::vector<BodyPose> pb = PosesOf(world_, b);
    if (s >= 1) {
      out->poses = pb;
    } else {
      for (size_t i = 0; i < out->poses.size(); ++i) {
        BodyPose& p = out->poses[i];
        p.position = (1 - s) * p.position + s * pb[i].position;
        p.rotation = p.rotation.slerp(s, pb[i].rotation).normalized();
      }
    }
  }
  const State& st = world_.state();
  out->guides.resize(guided_.size());
  for (size_t k = 0; k < guided_.size(); ++k) {
    const size_t i = guided_[k];
    GuideMark& g = out->guides[k];
    g.body = static_cast<int>(i);
    g.active = st.bodies[i].active;
    g.target = st.guidance[i].target;
    g.force = st.guidance[i].force / model.bodies[i].translation->max_force;
    g.trail.swap(state_.trails[k]);
    state_.trails[k].clear();
  }
  out->samples.swap(state_.samples);
  state_.samples.clear();
  out->contacts.clear();
  for (const Contact& c : world_.contacts()) {
    if (c.separation > kShownContactSeparation) continue;
    out->contacts.push_back({0.5 * (c.point_a + c.point_b), c.normal, c.body_a, c.body_b});
  }
  // Deformable pairs touch through their flesh while their cores stay apart: their mark is
  // the centre of pressure of the contact surface.
  for (const FleshPair& p : world_.flesh_pairs()) {
    if (!p.patch.touching) continue;
    const Vec3 n = p.a < p.b ? Vec3(-p.patch.normal) : p.patch.normal;  // first to second body
    out->contacts.push_back({p.patch.centre_of_pressure, n, std::min(p.a, p.b), std::max(p.a, p.b)});
  }
  // The deformed surfaces, at the frame's own (interpolated) poses.
  if (make_meshes_) {
    world_.FleshMeshes(out->poses, &out->meshes);
  } else {
    out->meshes.clear();
  }
}

bool FrameSampler::Run(std::int64_t last, const std::function<bool(const FrameSnapshot&)>& on_frame,
                       const std::function<bool()>& on_step) {
  const Model& model = world_.model();
  const double h = world_.SubstepLength();
  const double eps = 0.5e-9 * h;
  FrameSnapshot snapshot;
  // Frames at or before the current time are taken from the current state.
  while (state_.next_frame <= last &&
         model.FrameTime(static_cast<int>(state_.next_frame)) <= world_.state().time + eps) {
    MakeSnapshot(state_.next_frame, world_.state().bodies, world_.state().bodies, 0, &snapshot);
    ++state_.next_frame;
    if (!on_frame(snapshot)) return false;
  }
  bool stop = false;
  std::vector<FrameSnapshot> made;  // the frames of this timestep, handed out after it
  while (state_.next_frame <= last && !stop) {
    made.clear();
    std::int64_t next = state_.next_frame;
    world_.Step([&](const std::vector<BodyState>& before, double time_before, const State& after) {
      while (next <= last && model.FrameTime(static_cast<int>(next)) <= after.time + eps) {
        const double s = (model.FrameTime(static_cast<int>(next)) - time_before) /
                         (after.time - time_before);
        MakeSnapshot(next, before, after.bodies, s, &made.emplace_back());
        ++next;
      }
    });
    if (world_.failed()) return false;  // World::failure() says why; no frame saw the blow-up
    GatherStep();
    // A frame at the timestep's end shows the state after it: its samples end with that
    // timestep's (the guidance is computed at the end of the timestep, after the frame was
    // made), so that the frames' samples are the telemetry up to the last frame's time.
    if (!made.empty() &&
        model.FrameTime(static_cast<int>(made.back().frame)) >= world_.state().time - eps) {
      std::vector<GuideSample>& to = made.back().samples;
      to.insert(to.end(), state_.samples.begin(), state_.samples.end());
      state_.samples.clear();
    }
    for (const FrameSnapshot& f : made) {
      ++state_.next_frame;
      if (!on_frame(f)) {
        stop = true;
        break;
      }
    }
    if (!stop && on_step && !on_step()) stop = true;
  }
  return !stop;
}

bool RunFrames(World& world, std::int64_t first, std::int64_t last,
               const std::function<bool(const FrameSnapshot&)>& on_frame,
               const std::function<void(const FrameSnapshot&)>& on_skipped_frame) {
  FrameSampler sampler(world);
  return sampler.Run(last, [&](const FrameSnapshot& f) {
    if (f.frame >= first) return on_frame(f);
    if (on_skipped_frame) on_skipped_frame(f);
    return true;
  });
}

void EncodeSamplerState(const SamplerState& s, std::string* out) {
  ByteWriter w(out);
  w.U32(kSamplerMagic);
  w.I64(s.next_frame);
  w.U64(s.trails.size());
  for (const std::vector<Vec3>& t : s.trails) {
    w.U64(t.size());
    for (const Vec3& p : t) {
      w.F64(p.x());
      w.F64(p.y());
      w.F64(p.z());
    }
  }
  w.U64(s.samples.size());
  for (const GuideSample& g : s.samples) PutGuideSample(w, g);
}

Status DecodeSamplerState(std::string_view bytes, const Model& model, SamplerState* out) {
  ByteReader r(bytes);
  SamplerState s;
  if (r.U32() != kSamplerMagic) return Status::Error("not a guidesim frame sampler state");
  s.next_frame = r.I64();
  size_t guided = 0;
  for (const Body& b : model.bodies) guided += b.translation ? 1 : 0;
  const size_t k = r.Count(8);
  if (!r.ok() || k != guided) {
    return Status::Error("frame sampler state has " + std::to_string(k) +
                         " guided bodies, the scene " + std::to_string(guided));
  }
  s.trails.resize(k);
  for (std::vector<Vec3>& t : s.trails) {
    t.resize(r.Count(24));
    for (Vec3& p : t) {
      const double x = r.F64(), y = r.F64(), z = r.F64();
      p = Vec3(x, y, z);
    }
  }
  s.samples.resize(r.Count(kGuideSampleBytes));
  for (GuideSample& g : s.samples) {
    if (!GetGuideSample(r, &g) || g.body < 0 ||
        g.body >= static_cast<int>(model.bodies.size())) {
      r.Fail();
      break;
    }
  }
  if (!r.ok() || !r.AtEnd() || s.next_frame < 0 || s.next_frame > model.FrameCount()) {
    return Status::Error("frame sampler state is damaged");
  }
  *out = std::move(s);
  return OkStatus();
}

}  // namespace guidesim
