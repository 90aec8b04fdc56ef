#pragma once
// The frames of a shot, for every command that reads them (render, export, report): from a
// simulation cache (simulate --cache), the frames it lacks simulated from its last
// checkpoint, or by simulating from t = 0.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "cache/cache.h"
#include "core/profile.h"
#include "core/status.h"
#include "scene/model.h"
#include "sim/frames.h"
#include "sim/world.h"
#include "snapshot/snapshot.h"

namespace guidesim {

// The scene file has been loaded already; this only bounds the read for the cache's scene
// hash, should it have grown since.
inline constexpr std::uint64_t kMaxShotSceneBytes = std::uint64_t{256} << 20;  // 256 MiB

// A cache checkpoint's payload: the World's State, then the FrameSampler's (sizes first).
std::string EncodeShotCheckpoint(const State& state, const SamplerState& sampler);
Status DecodeShotCheckpoint(const std::string& payload, const Model& model, State* state,
                            SamplerState* sampler);

// Where the frames of a shot come from: a simulation from t = 0, or a cache (its frames,
// then a simulation from its last checkpoint for the frames it does not hold).
class FrameSource {
 public:
  FrameSource(const Model& model, StepProfile* profile) : model_(model), profile_(profile) {}

  // Reads the cache at `path` (its identity must be `identity`) for frames 0..last; *note
  // says which frames will be simulated when the cache stops before `last` ("" if none).
  Status OpenCache(const std::string& path, const CacheIdentity& identity, std::int64_t last,
                   std::string* note);
  // Or: every frame by simulating from t = 0.
  void StartSimulation();
  // Whether simulated frames get the deformed surfaces (FrameSampler::SetMakeMeshes); call
  // after OpenCache or StartSimulation.
  void SetMakeMeshes(bool make) {
    if (sampler_) sampler_->SetMakeMeshes(make);
  }

  // Called with each script transition of the simulated frames as it fires
  // (World::DescribeTransition; render -v). A cache holds none: its frames give nothing.
  void SetTransitionLog(std::function<void(const std::string&)> log) { log_ = std::move(log); }

  // Calls on_frame for frames 0..last in order. *stopped: on_frame returned false.
  Status Run(std::int64_t last, const std::function<bool(const FrameSnapshot&)>& on_frame,
             bool* stopped);

  // World::substeps_capped of the simulation, if one ran.
  std::int64_t substeps_capped() const { return world_ ? world_->substeps_capped() : 0; }

 private:
  const Model& model_;
  StepProfile* profile_;
  std::optional<CacheReader> cache_;
  std::int64_t cached_ = 0;  // frames 0..cached_-1 come from the cache
  std::optional<World> world_;
  std::optional<FrameSampler> sampler_;
  std::function<void(const std::string&)> log_;
};

struct ShotFramesOptions {
  std::string scene_path;        // the scene file: its bytes are part of the cache's identity
  std::string cache;             // read this simulation cache ("": simulate)
  std::string build_id;          // what the cache must have been made by (BuildId())
  std::function<int()> stop;     // polled after each frame: a signal's number stops the run
  StepProfile* profile = nullptr;
  // false: the simulated frames have no deformed surfaces (FrameSnapshot::meshes), for a
  // reader that does not draw them (frames read from a cache keep theirs).
  bool meshes = true;
};

struct ShotFramesResult {
  bool stopped = false;          // on_frame returned false or stop() returned a signal
  int signal = 0;                // the signal stop() returned (0: none)
  std::string note;              // e.g. "cache 'c.gscache' stops at frame 40 of 101: frames
                                 // 25 to 100 are simulated from its checkpoint at frame 25"
  std::int64_t substeps_capped = 0;  // World::substeps_capped of the simulation, if one ran
};

// Calls on_frame for frames 0..last (last -1: the model's last frame) in order. Errors: the
// scene file cannot be read, the cache cannot be read or is another scene's or build's; the
// world blew up (its failure).
Status ForEachShotFrame(const Model& model, const ShotFramesOptions& options, std::int64_t last,
                        const std::function<bool(const FrameSnapshot&)>& on_frame,
                        ShotFramesResult* result);

}  // namespace guidesim
