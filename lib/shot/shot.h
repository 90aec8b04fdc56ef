#pragma once
// The shot pipeline: one lib-level piece that every command drives (render today; export,
// report and the farm scripts next). A shot is
//
//   frames from the simulation (World + FrameSampler) or from a simulation cache
//     -> FrameSnapshot -> Renderer (+ overlays) -> Image -> PNG files (FrameWriter: encode and
//     write on worker threads) and/or a video (ffmpeg) -> the folder's manifest.json
//
// and, for `simulate`, the simulation alone, writing the telemetry CSV and/or a simulation
// cache (cache/cache.h) with its checkpoints, resumable. Both report what happened as a
// ShotResult; the command line prints it (app/commands.cpp).
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>

#include "cache/cache.h"
#include "core/profile.h"
#include "render/renderer.h"
#include "scene/model.h"

namespace guidesim {

enum class ShotExit {
  kOk,
  kUsage,        // bad input (exit status 2): nothing was written
  kFailure,      // a runtime failure (exit status 1)
  kInterrupted,  // SIGINT or SIGTERM (exit status 128 + signal)
};

struct ShotResult {
  ShotExit exit = ShotExit::kOk;
  std::string error;             // kUsage, kFailure: the message
  std::string note;              // a line to print after the error or the summary ("" none)
  int signal = 0;                // kInterrupted: the signal's number
  double wall = 0;               // seconds from the first frame or step
  // render
  int written = 0;               // frames rendered by this run (into files, the video or both)
  int kept = 0;                  // frames kept by --resume
  int relooked = 0;              // --resume: frames of the same state drawn again, their look
                                 // (overlays, FrameLook) other than this run's
  int listed = 0;                // frames the manifest lists
  std::filesystem::path dir;     // the output folder
  std::int64_t first = 0, last = 0;  // the frames asked for
  // simulate
  std::int64_t steps = 0;        // timesteps of the shot
  std::int64_t steps_done = 0;   // done by this run (without the ones a resume skipped)
  double time = 0;               // simulated time reached (unit: s)
  int contacts_max = 0;
  // Timesteps whose deformable impacts wanted more than the most substeps (World::substeps_capped).
  std::int64_t substeps_capped = 0;
  bool world_failed = false;     // kFailure: the guard stopped the world (error says why)
  std::int64_t resumed_from = -1;  // --resume: the frame of the checkpoint it started from
};

struct RenderShotOptions {
  std::string scene_path;        // its bytes go into the manifest's scene hash
  RenderOptions render;
  std::string output;            // the frames' folder; empty: out/NAME
  std::int64_t first = 0, last = -1;  // frames to render; last -1: the last frame
  std::string video;             // also pipe the frames into ffmpeg: .mp4, .webm or .gif
  bool no_frames = false;        // with video: no PNG files
  int encode_threads = 1;        // PNG encoding threads beside rendering; 0: inline
  bool resume = false;           // keep the frames that match the folder's manifest
  bool force = false;            // overwrite a folder made by another shot
  // One chunk of a farm render (render --chunk): frames first..last into the folder while other
  // chunks render theirs into it too; listed in chunks/chunk_AAAAA-BBBBB.json, not
  // manifest.json (shot/shot_folder.h); --resume also keeps what manifest.json lists. No video.
  bool chunk = false;
  std::string cache;             // render the frames a simulation cache holds
  std::string build_id;          // what a cache must have been made by
  bool progress = false;         // a progress bar on stderr
  StepProfile* profile = nullptr;  // per-phase times (render --profile)
  std::function<int()> stop;     // polled after each frame: a signal's number stops the shot
  // Called with each script transition of the simulated frames as it fires (render -v;
  // FrameSource::SetTransitionLog). Frames read from a cache give none.
  std::function<void(const std::string&)> on_transition;
};

ShotResult RenderShot(const Model& model, const RenderShotOptions& options);

struct SimulateShotOptions {
  std::string scene_path;        // its bytes go into the cache's scene hash
  std::string csv;               // telemetry CSV ("" none)
  std::string contacts_csv;      // contacts CSV ("" none)
  std::string events_csv;        // the scripts' transitions (EventsHeader; "" none)
  // Called with each script transition as it fires (World::DescribeTransition), for -v.
  std::function<void(const std::string&)> on_transition;
  std::string cache;             // simulation cache ("" none)
  int checkpoint_every = 25;     // frames between the cache's checkpoints
  bool resume = false;           // continue the cache from its last checkpoint
  std::string build_id;
  bool progress = false;
  StepProfile* profile = nullptr;
  std::function<int()> stop;     // polled after each timestep
};

ShotResult SimulateShot(const Model& model, const SimulateShotOptions& options);

// render's folder when -o is not given: out/NAME. An error when NAME is not one plain path
// component (out/NAME would not be inside out/).
Status DefaultOutputFolder(const std::string& name, std::filesystem::path* dir);

}  // namespace guidesim
