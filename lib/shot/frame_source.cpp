#include "shot/frame_source.h"

#include <algorithm>
#include <chrono>

#include "core/bytes.h"
#include "core/regular_file.h"
#include "sim/state_io.h"
#include "shot/identity.h"

namespace guidesim {

// The checkpoint payload: the World's State, then the FrameSampler's (sizes first).
std::string EncodeShotCheckpoint(const State& state, const SamplerState& sampler) {
  std::string a, b;
  EncodeState(state, &a);
  EncodeSamplerState(sampler, &b);
  std::string out;
  ByteWriter w(&out);
  w.String(a);
  w.String(b);
  return out;
}

Status DecodeShotCheckpoint(const std::string& payload, const Model& model, State* state,
                            SamplerState* sampler) {
  ByteReader r(payload);
  const std::string a = r.String(payload.size()), b = r.String(payload.size());
  if (!r.ok() || !r.AtEnd()) return Status::Error("checkpoint is damaged");
  if (Status s = DecodeState(a, model, state); !s.ok()) return s;
  return DecodeSamplerState(b, model, sampler);
}

Status FrameSource::OpenCache(const std::string& path, const CacheIdentity& identity,
                              std::int64_t last, std::string* note) {
  CacheReader reader;
  if (Status s = CacheReader::Open(path, identity, &reader); !s.ok()) return s;
  cache_.emplace(std::move(reader));
  cached_ = std::min<std::int64_t>(cache_->frames(), last + 1);
  if (cached_ <= last) {
    // The cache stops before the last frame wanted: simulate from its last checkpoint.
    std::optional<CacheCheckpoint> cp;
    if (Status s = cache_->CheckpointAtOrBefore(cache_->frames(), &cp); !s.ok()) return s;
    State state;
    SamplerState sampler;
    if (cp) {
      if (Status s = DecodeShotCheckpoint(cp->payload, model_, &state, &sampler); !s.ok()) {
        return s.Prefixed("cache '" + path + "': ");
      }
      world_.emplace(model_, std::move(state));
      sampler_.emplace(*world_, std::move(sampler));
      cached_ = cp->next_frame;
    } else {
      world_.emplace(model_);
      sampler_.emplace(*world_);
      cached_ = 0;
    }
    *note = cache_->note() + ": frames " + std::to_string(cached_) +
            " to " + std::to_string(last) + " are simulated" +
            (cp ? " from its checkpoint at frame " + std::to_string(cached_) : " from t = 0");
  }
  return OkStatus();
}

void FrameSource::StartSimulation() {
  world_.emplace(model_);
  sampler_.emplace(*world_);
}

Status FrameSource::Run(std::int64_t last,
                        const std::function<bool(const FrameSnapshot&)>& on_frame, bool* stopped) {
  *stopped = false;
  FrameSnapshot snapshot;
  for (std::int64_t i = 0; i < cached_ && i <= last; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    if (Status s = cache_->ReadFrame(i, &snapshot); !s.ok()) return s;
    if (profile_) {
      profile_->Add(Phase::kSnapshot, std::chrono::duration_cast<std::chrono::nanoseconds>(
                                          std::chrono::steady_clock::now() - t0)
                                          .count());
    }
    if (!on_frame(snapshot)) {
      *stopped = true;
      return OkStatus();
    }
  }
  if (!sampler_ || cached_ > last) return OkStatus();
  world_->SetProfile(profile_);
  sampler_->SetProfile(profile_);
  auto log = [&]() {
    for (const ScriptLogEntry& e : world_->script_log()) log_(world_->DescribeTransition(e));
    return true;
  };
  if (log_ && world_->state().step == 0) log();  // the scripts' start
  if (!sampler_->Run(last, on_frame, log_ ? std::function<bool()>(log) : nullptr)) {
    if (world_->failed()) return Status::Error(world_->failure());
    *stopped = true;
  }
  return OkStatus();
}

Status ForEachShotFrame(const Model& model, const ShotFramesOptions& o, std::int64_t last,
                        const std::function<bool(const FrameSnapshot&)>& on_frame,
                        ShotFramesResult* result) {
  *result = ShotFramesResult();
  if (last < 0) last = model.FrameCount() - 1;
  FrameSource source(model, o.profile);
  if (!o.cache.empty()) {
    std::string scene_bytes;
    if (Status s = ReadRegularFile(o.scene_path, kMaxShotSceneBytes, &scene_bytes); !s.ok()) {
      return s.Prefixed("cannot read '" + o.scene_path + "': ");
    }
    const CacheIdentity identity =
        ShotCacheIdentity(o.build_id, ShotSceneHash(scene_bytes, model), model);
    if (Status s = source.OpenCache(o.cache, identity, last, &result->note); !s.ok()) return s;
  } else {
    source.StartSimulation();
  }
  source.SetMakeMeshes(o.meshes);
  bool stopped = false;
  Status status = source.Run(
      last,
      [&](const FrameSnapshot& f) {
        if (!on_frame(f)) return false;
        if (o.stop) result->signal = o.stop();
        return result->signal == 0;
      },
      &stopped);
  result->stopped = stopped;
  result->substeps_capped = source.substeps_capped();
  return status;
}

}  // namespace guidesim
