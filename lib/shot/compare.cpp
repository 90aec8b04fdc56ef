#include "shot/compare.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>

#include "control/target.h"
#include "core/atomic_file.h"
#include "core/hash.h"
#include "core/progress.h"
#include "core/regular_file.h"
#include "io/frame_writer.h"
#include "io/video.h"
#include "render/label.h"
#include "render/overlay_builder.h"
#include "render/renderer.h"
#include "shot/frame_source.h"
#include "shot/manifest.h"
#include "shot/shot_folder.h"
#include "sim/frames.h"
#include "sim/world.h"
#include "guidesim/version.h"

namespace guidesim {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

ShotResult Fail(ShotExit exit, std::string error) {
  ShotResult r;
  r.exit = exit;
  r.error = std::move(error);
  return r;
}

std::string Seconds(double t) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f s", t);
  return b;
}

// One shot's frames, one at a time: the sampler is run one timestep at a time (its on_step
// stops it), so that every frame is interpolated within its own timestep as a full run does.
class FrameQueue {
 public:
  explicit FrameQueue(const Model& model) : world_(model), sampler_(world_) {}
  // The next frame into *out. Error: the world blew up.
  Status Next(std::int64_t last, FrameSnapshot* out) {
    while (frames_.empty()) {
      const std::int64_t before = sampler_.state().next_frame;
      sampler_.Run(last, [&](const FrameSnapshot& f) {
        frames_.push_back(f);
        return true;
      }, [] { return false; });
      if (world_.failed()) return Status::Error(world_.failure());
      if (frames_.empty() && sampler_.state().next_frame == before && before > last) {
        return Status::Error("no frame after frame " + std::to_string(last));
      }
    }
    *out = std::move(frames_.front());
    frames_.pop_front();
    return OkStatus();
  }
  std::int64_t substeps_capped() const { return world_.substeps_capped(); }

 private:
  World world_;
  FrameSampler sampler_;
  std::deque<FrameSnapshot> frames_;
};

void Blit(const Image& panel, int x0, Image* out) {
  for (int y = 0; y < panel.height; ++y) {
    std::copy(panel.Pixel(0, y), panel.Pixel(0, y) + 3 * panel.width, out->Pixel(x0, y));
  }
}

}  // namespace

Status MeasureGuidedArrivals(const Model& model, std::vector<GuidedArrival>* out) {
  out->clear();
  for (size_t i = 0; i < model.bodies.size(); ++i) {
    const Body& b = model.bodies[i];
    if (b.translation) {
      out->push_back({static_cast<int>(i), false, b.translation->loop, false, 0});
    }
    if (b.rotation_actuator) {
      out->push_back({static_cast<int>(i), true, b.rotation_actuator->loop, false, 0});
    }
  }
  if (out->empty()) return OkStatus();
  World world(model);
  const std::int64_t steps = model.StepCount();
  size_t left = out->size();
  auto look = [&]() {
    const State& s = world.state();
    for (GuidedArrival& a : *out) {
      if (a.reached) continue;
      const size_t i = static_cast<size_t>(a.body);
      if (!s.bodies[i].active) continue;
      const GuidanceState& g = s.guidance[i];
      const double end = a.rotation ? world.compiled().rotation_paths[i]->MaxParam()
                                    : world.compiled().paths[i]->MaxParam();
      if ((a.rotation ? g.target_ru : g.target_u) >= end) {
        a.reached = true;
        a.T = s.time - model.bodies[i].spawn_time;
        --left;
      }
    }
  };
  look();
  while (left > 0 && world.state().step < steps) {
    world.Step();
    if (world.failed()) return Status::Error("the guided shot: " + world.failure());
    look();
  }
  for (GuidedArrival& a : *out) {
    if (!a.reached) a.T = model.duration - model.bodies[static_cast<size_t>(a.body)].spawn_time;
  }
  return OkStatus();
}

Model TimedModel(const Model& model, const std::vector<GuidedArrival>& arrivals) {
  Model timed = model;
  for (const GuidedArrival& a : arrivals) {
    Body& b = timed.bodies[static_cast<size_t>(a.body)];
    if (a.rotation) {
      b.rotation_actuator->timed_arrival = a.T;
    } else {
      b.translation->timed_arrival = a.T;
    }
  }
  return timed;
}

std::string DescribeArrivals(const Model& model, const std::vector<GuidedArrival>& arrivals) {
  std::string s;
  for (const GuidedArrival& a : arrivals) {
    if (!s.empty()) s += "; ";
    s += "'" + model.bodies[static_cast<size_t>(a.body)].name + "' " +
         (a.rotation ? "rotation" : "translation") + (a.loop ? " (loop, one lap)" : "") +
         ": T = " + Seconds(a.T) + (a.reached ? "" : " (the guided target never got there)");
  }
  return s;
}

std::string GuidedPanelLabel(const Model& model) {
  std::optional<double> d;
  int guided = 0;
  for (const Body& b : model.bodies) {
    if (b.translation) {
      ++guided;
      d = b.translation->basic_distance;
    }
  }
  if (guided == 1) {
    char b[96];
    std::snprintf(b, sizeof b, "guided (basic distance %.2g m, target waits)", *d);
    return b;
  }
  return "guided (target waits)";
}

std::string TimedPanelLabel(const Model&) { return "timed keyframes (constant speed, no waiting)"; }

ShotResult RenderCompareShot(const Model& m, const RenderShotOptions& o) {
  if (!o.cache.empty()) {
    return Fail(ShotExit::kUsage, "--compare cannot read --cache: it simulates both shots "
                                  "(the guided one and the timed one) itself");
  }
  if (o.resume) {
    return Fail(ShotExit::kUsage, "--compare cannot --resume: its frames are rendered anew");
  }
  if (o.profile) {
    return Fail(ShotExit::kUsage, "--compare cannot --profile: it runs two simulations and "
                                  "two renderers (profile a plain render instead)");
  }
  if (std::none_of(m.bodies.begin(), m.bodies.end(), [](const Body& b) {
        return b.translation.has_value() || b.rotation_actuator.has_value();
      })) {
    return Fail(ShotExit::kUsage, "--compare timed: the scene has no actuators, so the guided "
                                  "and the timed shot would be the same");
  }
  const RenderOptions& options = o.render;
  const std::int64_t first = o.first;
  const std::int64_t last = o.last < 0 ? m.FrameCount() - 1 : o.last;
  const int W = options.width, H = options.height;
  if (2LL * W > kMaxCompareFrameWidth) {
    return Fail(ShotExit::kUsage, "--compare: the frames would be " + std::to_string(2LL * W) +
                                      " pixels wide (2 x " + std::to_string(W) + "), past the "
                                      "limit of " + std::to_string(kMaxCompareFrameWidth) +
                                      ": choose a smaller --width");
  }
  fs::path dir(o.output);
  if (o.output.empty()) {
    if (Status s = DefaultOutputFolder(m.name, &dir); !s.ok()) return Fail(ShotExit::kUsage, s.message());
    dir += "_compare_timed";
  }
  if (!o.video.empty()) {
    if (Status s = VideoWriter::CheckFolder(o.video); !s.ok()) return Fail(ShotExit::kFailure, s.message());
  }
  std::string scene_bytes;
  if (Status s = ReadRegularFile(o.scene_path, kMaxShotSceneBytes, &scene_bytes); !s.ok()) {
    return Fail(ShotExit::kFailure, "cannot read '" + o.scene_path + "': " + s.message());
  }
  std::unique_ptr<LabelFont> font;
  if (Status s = LabelFont::Load(&font); !s.ok()) return Fail(ShotExit::kFailure, s.message());

  const auto t0 = Clock::now();
  // The travel times, from the guided shot.
  std::vector<GuidedArrival> arrivals;
  if (Status s = MeasureGuidedArrivals(m, &arrivals); !s.ok()) {
    return Fail(ShotExit::kFailure, s.message());
  }
  const Model timed = TimedModel(m, arrivals);

  const bool frames_to_folder = !o.no_frames;
  ShotFolder folder;  // made, checked writable and locked before any work (shot/shot_folder.h)
  if (frames_to_folder) {
    if (Status s = folder.Open(dir); !s.ok()) return Fail(ShotExit::kFailure, s.message());
  }
  auto remove_if_made = [&]() { folder.RemoveIfMade(); };
  auto fail_clean = [&](ShotExit exit, std::string error) {
    remove_if_made();
    return Fail(exit, std::move(error));
  };

  Manifest manifest = NewShotManifest(m, scene_bytes, 2 * W, H, options.samples,
                                      OverlayNames(options.overlays));
  const std::string look = FrameLook(2 * W, H, options.samples, manifest.overlays);
  const fs::path manifest_path = dir / "manifest.json";
  if (frames_to_folder) {
    std::map<std::string, FrameEntry> same_shot;  // --resume is refused: not kept
    if (Status s = CheckFramesHaveManifest(folder.folder(), o.force); !s.ok()) {
      return fail_clean(ShotExit::kFailure, s.message());
    }
    if (Status s = CheckShotManifest(folder.folder(), manifest, o.force, &same_shot); !s.ok()) {
      return fail_clean(ShotExit::kFailure, s.message());
    }
  }
  ManifestSchedule schedule;
  auto write_manifest = [&]() { return schedule.Write(folder.folder(), "manifest.json", manifest); };

  VideoWriter video;
  if (!o.video.empty()) {
    if (Status s = video.Open(o.video, 2 * W, H, m.fps); !s.ok()) {
      return fail_clean(ShotExit::kFailure, s.message());
    }
  }
  std::unique_ptr<Renderer> guided_renderer, timed_renderer;
  if (Status s = Renderer::Create(m, options, &guided_renderer); !s.ok()) {
    return fail_clean(ShotExit::kFailure, s.message());
  }
  if (Status s = Renderer::Create(timed, options, &timed_renderer); !s.ok()) {
    return fail_clean(ShotExit::kFailure, s.message());
  }
  OverlayBuilder guided_overlay(m), timed_overlay(timed);
  OverlayData marks;
  FrameQueue guided_frames(m), timed_frames(timed);
  const std::string labels[2] = {GuidedPanelLabel(m), TimedPanelLabel(timed)};
  const int label_px = std::max(kMinLabelPixels, H / kLabelHeightDivisor);
  const std::array<std::uint8_t, 3> text_rgb{kLabelColor[0], kLabelColor[1], kLabelColor[2]};
  const std::array<std::uint8_t, 3> box_rgb{kLabelBoxColor[0], kLabelBoxColor[1], kLabelBoxColor[2]};

  ShotResult result;
  result.dir = dir;
  result.first = first;
  result.last = last;
  Progress progress(static_cast<long>(last - first + 1), "frames", o.progress);
  FrameWriter writer(o.encode_threads);
  ManifestFrames submitted;  // being written, listed once whole (shot/shot_folder.h)
  auto collect_written = [&]() { submitted.Collect(writer, &manifest); };
  auto stop_signal = [&]() { return o.stop ? o.stop() : 0; };
  Status frame_status;
  FrameSnapshot a, b;
  Image panels[2];
  for (std::int64_t i = 0; i <= last && frame_status.ok(); ++i) {
    if (frame_status = guided_frames.Next(last, &a); !frame_status.ok()) break;
    if (Status s = timed_frames.Next(last, &b); !s.ok()) {
      frame_status = Status::Error("the timed shot: " + s.message());
      break;
    }
    Renderer* renderers[2] = {guided_renderer.get(), timed_renderer.get()};
    OverlayBuilder* overlays[2] = {&guided_overlay, &timed_overlay};
    const FrameSnapshot* shots[2] = {&a, &b};
    if (i < first) {
      for (int k = 0; k < 2 && frame_status.ok(); ++k) {
        renderers[k]->AdvanceCamera(*shots[k]);
        if (!options.overlays.empty()) frame_status = overlays[k]->Advance(*shots[k]);
      }
      continue;
    }
    for (int k = 0; k < 2 && frame_status.ok(); ++k) {
      if (!options.overlays.empty()) {
        frame_status = overlays[k]->Frame(*shots[k], &marks);
        if (!frame_status.ok()) break;
        renderers[k]->SetOverlay(marks);
      }
      frame_status = renderers[k]->Render(*shots[k], &panels[k]);
    }
    if (!frame_status.ok()) break;
    Image image(2 * W, H);
    for (int k = 0; k < 2; ++k) {
      font->DrawBoxed(&panels[k], label_px / 2, label_px / 2, labels[k], label_px, text_rgb, box_rgb);
      Blit(panels[k], k * W, &image);
    }
    // A thin dark seam between the panels (one pixel of each).
    for (int y = 0; y < H; ++y) {
      for (int x = W - 1; x <= W; ++x) {
        std::uint8_t* p = image.Pixel(x, y);
        p[0] = box_rgb[0];
        p[1] = box_rgb[1];
        p[2] = box_rgb[2];
      }
    }
    if (!o.video.empty()) {
      if (frame_status = video.Write(image); !frame_status.ok()) break;
    }
    const std::string name = FrameFileName(a.frame);
    if (frames_to_folder) {
      submitted.Submit(
          name, {HashHex(HashPoses(a.poses) ^ (HashPoses(b.poses) * 0x9e3779b97f4a7c15ULL)), look});
      if (!writer.Submit((dir / name).string(), std::move(image))) break;
    }
    ++result.written;
    progress.Update(result.written);
    if (frames_to_folder && result.written % 25 == 0 && schedule.Due()) {
      collect_written();
      if (frame_status = write_manifest(); !frame_status.ok()) break;
    }
    if (stop_signal() != 0) break;
  }
  const int signal = stop_signal();
  Status frame_error = writer.Finish();
  if (frame_error.ok() && !frame_status.ok()) frame_error = frame_status;
  result.substeps_capped = guided_frames.substeps_capped() + timed_frames.substeps_capped();
  collect_written();
  Status manifest_error;
  if (frames_to_folder) {
    if (!manifest.frames.empty()) {
      manifest_error = write_manifest();
    } else {
      remove_if_made();
    }
  }
  if (frame_error.ok() && manifest_error.ok() && !o.video.empty() && signal == 0) {
    frame_error = video.Close();
  }
  progress.Finish();
  result.listed = static_cast<int>(manifest.frames.size());
  result.wall = std::chrono::duration<double>(Clock::now() - t0).count();
  if (!frame_error.ok() || !manifest_error.ok()) {
    result.exit = ShotExit::kFailure;
    result.error = !frame_error.ok() ? frame_error.message() : manifest_error.message();
    return result;
  }
  if (signal != 0) {
    result.exit = ShotExit::kInterrupted;
    result.signal = signal;
    return result;
  }
  result.note = "timed targets: " + DescribeArrivals(m, arrivals);
  return result;
}

}  // namespace guidesim
