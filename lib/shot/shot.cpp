#include "shot/shot.h"

#include <cerrno>
#include <chrono>
#include <cstring>
#include <cstdio>
#include <map>
#include <memory>
#include <optional>

#include "core/atomic_file.h"
#include "core/bytes.h"
#include "core/hash.h"
#include "core/progress.h"
#include "core/regular_file.h"
#include "io/frame_writer.h"
#include "io/png.h"
#include "io/video.h"
#include "render/overlay_builder.h"
#include "shot/frame_source.h"
#include "shot/identity.h"
#include "shot/manifest.h"
#include "shot/shot_folder.h"
#include "sim/frames.h"
#include "sim/state_io.h"
#include "sim/telemetry.h"
#include "sim/world.h"
#include "guidesim/version.h"

namespace guidesim {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// The rows written to a CSV whose length the scene cannot bound before the run (the contacts
// CSV, the events CSV): past limits::kMaxCsvRows the run stops with an error, as --csv's
// length is refused before it starts.
struct RowBudget {
  const char* option;
  const std::string& path;
  std::int64_t rows = 0;
  Status Exceeded(double time) const {
    char when[64];
    std::snprintf(when, sizeof when, "%.6g", time);
    return Status::Error(std::string(option) + " '" + path + "' reached its limit of " +
                         std::to_string(limits::kMaxCsvRows) + " rows at t = " + when +
                         " s: nothing was written (shorten the duration, or write it for a part "
                         "of the shot)");
  }
};

ShotResult Fail(ShotExit exit, std::string error) {
  ShotResult r;
  r.exit = exit;
  r.error = std::move(error);
  return r;
}

}  // namespace

Status DefaultOutputFolder(const std::string& name, fs::path* dir) {
  // Defence in depth (the scene reader checks names too): out/NAME must be a folder inside
  // out/, so NAME is one plain path component.
  bool plain = !name.empty() && name != "." && name != "..";
  for (const char c : name) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '/' || c == '\\' || u < 0x20 || u == 0x7f) plain = false;
  }
  if (!plain) {
    return Status::Error(
        "the scene's name '" + name +
        "' cannot be a folder under out/ (it must be one path component: no '/', '\\' or "
        "control characters, not '.' or '..'): choose the output folder with -o");
  }
  *dir = fs::path("out") / name;
  return OkStatus();
}

ShotResult RenderShot(const Model& m, const RenderShotOptions& o) {
  const RenderOptions& options = o.render;
  const std::int64_t first = o.first;
  const std::int64_t last = o.last < 0 ? m.FrameCount() - 1 : o.last;

  // The output folder must exist and be writable before any work is done; with no_frames
  // nothing goes into it, and it is not made.
  fs::path dir(o.output);
  if (o.output.empty()) {
    if (Status s = DefaultOutputFolder(m.name, &dir); !s.ok()) return Fail(ShotExit::kUsage, s.message());
  }
  if (!o.video.empty()) {
    if (Status s = VideoWriter::CheckFolder(o.video); !s.ok()) return Fail(ShotExit::kFailure, s.message());
  }
  std::string scene_bytes;
  if (Status s = ReadRegularFile(o.scene_path, kMaxShotSceneBytes, &scene_bytes); !s.ok()) {
    return Fail(ShotExit::kFailure, "cannot read '" + o.scene_path + "': " + s.message());
  }
  // The frames' source, checked before anything is written.
  FrameSource source(m, o.profile);
  std::string source_note;
  if (!o.cache.empty()) {
    const CacheIdentity identity =
        ShotCacheIdentity(o.build_id, ShotSceneHash(scene_bytes, m), m);
    if (Status s = source.OpenCache(o.cache, identity, last, &source_note); !s.ok()) {
      return Fail(ShotExit::kFailure, s.message());
    }
  } else {
    source.StartSimulation();
  }
  if (o.on_transition) source.SetTransitionLog(o.on_transition);

  const bool frames_to_folder = !o.no_frames;
  if (o.chunk && !o.video.empty()) {
    return Fail(ShotExit::kUsage, "a chunk of a farm render makes no video (guidesim merge does)");
  }
  ShotFolder folder;  // made, checked writable and locked before any work
  if (frames_to_folder) {
    // A chunk shares the folder with the other chunks and locks its own frames.
    if (Status s = folder.Open(dir, o.chunk ? FolderLock::Mode::kShared : FolderLock::Mode::kExclusive);
        !s.ok()) {
      return Fail(ShotExit::kFailure, s.message());
    }
  }
  // Nothing was written: remove the folders this run made.
  auto remove_if_made = [&]() { folder.RemoveIfMade(); };
  auto fail_clean = [&](ShotExit exit, std::string error) {
    remove_if_made();
    return Fail(exit, std::move(error));
  };
  if (o.chunk) {
    if (Status s = folder.LockChunk(first, last); !s.ok()) return fail_clean(ShotExit::kFailure, s.message());
  }

  // The folder's manifest: what shot its frames belong to (a chunk's: its own, in chunks/).
  Manifest manifest = NewShotManifest(m, scene_bytes, options.width, options.height,
                                      options.samples, OverlayNames(options.overlays));
  const std::string look = FrameLook(options.width, options.height, options.samples,
                                     manifest.overlays);
  const fs::path manifest_file =
      o.chunk ? fs::path(kChunksFolder) / ChunkManifestName(first, last) : fs::path("manifest.json");
  const fs::path manifest_path = dir / manifest_file;
  std::map<std::string, FrameEntry> existing;  // frames --resume may keep
  if (frames_to_folder) {
    std::map<std::string, FrameEntry> same_shot;
    if (Status s = CheckFramesHaveManifest(folder.folder(), o.force); !s.ok()) {
      return fail_clean(ShotExit::kFailure, s.message());
    }
    if (Status s = CheckShotManifest(folder.folder(), manifest, o.force, &same_shot); !s.ok()) {
      return fail_clean(ShotExit::kFailure, s.message());
    }
    if (o.resume && o.video.empty()) existing = std::move(same_shot);
    if (o.chunk) {
      // The other chunks' lists too (of this shot, or refused): --resume keeps what any of
      // them has, whatever the chunks' sizes were.
      if (Status s = CheckChunkManifests(folder.folder(), folder.chunks(), manifest, o.force,
                                         &same_shot);
          !s.ok()) {
        return fail_clean(ShotExit::kFailure, s.message());
      }
      if (o.resume) existing.insert(same_shot.begin(), same_shot.end());
    }
  }
  const Folder& manifest_folder = o.chunk ? folder.chunks() : folder.folder();
  const std::string manifest_name = manifest_file.filename().string();
  ManifestSchedule schedule;
  auto write_manifest = [&]() {
    return schedule.Write(manifest_folder, manifest_name, manifest);
  };

  VideoWriter video;
  if (!o.video.empty()) {
    if (Status s = video.Open(o.video, options.width, options.height, m.fps); !s.ok()) {
      return fail_clean(ShotExit::kFailure, s.message());
    }
  }
  std::unique_ptr<Renderer> renderer;
  if (Status s = Renderer::Create(m, options, &renderer); !s.ok()) {
    return fail_clean(ShotExit::kFailure, s.message());
  }
  if (frames_to_folder && o.chunk) {
    // A chunk's list is there before its first frame: a folder never holds frames that no
    // list claims (CheckFramesHaveManifest), even while its chunks run. A chunk that writes
    // no frame removes it again (below).
    if (Status s = write_manifest(); !s.ok()) return fail_clean(ShotExit::kFailure, s.message());
  }
  OverlayBuilder overlay(m);
  OverlayData marks;
  Image image;
  ShotResult result;
  result.dir = dir;
  result.first = first;
  result.last = last;
  Progress progress(static_cast<long>(last - first + 1), "frames", o.progress);
  const auto t0 = Clock::now();
  // Simulation and rendering here; encoding and writing on the writer's threads, overlapping.
  FrameWriter writer(o.encode_threads);
  // The manifest lists only frames whole on disk: those the writer has finished.
  ManifestFrames submitted;  // being written, listed once whole (shot/shot_folder.h)
  auto collect_written = [&]() { submitted.Collect(writer, &manifest); };
  auto stop_signal = [&]() { return o.stop ? o.stop() : 0; };
  Status frame_status;
  bool stopped = false;
  const Status source_status = source.Run(last, [&](const FrameSnapshot& f) {
    if (f.frame < first) {
      // Frames before --frames A: the camera still moves and the trails still grow.
      renderer->AdvanceCamera(f);
      if (!options.overlays.empty()) frame_status = overlay.Advance(f);
      return frame_status.ok();
    }
    const std::string name = FrameFileName(f.frame);
    const std::string state_hash = HashHex(HashPoses(f.poses));
    if (!options.overlays.empty()) {
      frame_status = overlay.Frame(f, &marks);
      if (!frame_status.ok()) return false;
    }
    const FrameEntry entry{state_hash, look};
    if (auto it = existing.find(name); it != existing.end() && it->second.state_hash == state_hash) {
      Image old;  // --resume: the file must be a valid PNG of the right size, and no link
      if (it->second.look != look) {
        ++result.relooked;  // drawn with other options (overlays): drawn again
      } else if (folder.folder().IsRegularFile(name) && ReadPng((dir / name).string(), &old).ok() &&
                 old.width == options.width && old.height == options.height) {
        manifest.frames[name] = entry;
        renderer->AdvanceCamera(f);  // a smoothed follow camera sees every frame
        ++result.kept;
        progress.Update(result.written + result.kept);
        return stop_signal() == 0;
      }
    }
    if (!options.overlays.empty()) renderer->SetOverlay(marks);
    {
      PhaseTimer timer(o.profile, Phase::kRender);
      frame_status = renderer->Render(f, &image);
    }
    if (!frame_status.ok()) return false;
    if (!o.video.empty()) {
      PhaseTimer timer(o.profile, Phase::kWrite);
      frame_status = video.Write(image);
      if (!frame_status.ok()) return false;
    }
    // Moved, not copied: the renderer makes a new buffer for the next frame.
    if (frames_to_folder) {
      submitted.Submit(name, entry);
      if (!writer.Submit((dir / name).string(), std::move(image))) return false;
    }
    ++result.written;
    if (o.profile) ++o.profile->frames;
    progress.Update(result.written + result.kept);
    if (frames_to_folder && result.written % 25 == 0 && schedule.Due()) {
      collect_written();
      frame_status = write_manifest();
      if (!frame_status.ok()) return false;
    }
    return stop_signal() == 0;  // Ctrl-C or SIGTERM: stop after this frame
  }, &stopped);
  const int signal = stop_signal();
  const bool interrupted = signal != 0;
  // Errors: of the frames (rendering, the video, a PNG), then of the manifest.
  Status frame_error = writer.Finish();
  if (o.profile) {
    o.profile->Add(Phase::kEncode, writer.encode_nanoseconds());
    o.profile->Add(Phase::kWrite, writer.write_nanoseconds());
  }
  if (frame_error.ok() && !frame_status.ok()) frame_error = frame_status;
  // The guard stopped the world (or the cache could not be read): the frames before are
  // sound and kept.
  if (frame_error.ok() && !source_status.ok()) frame_error = source_status;
  result.substeps_capped = source.substeps_capped();
  collect_written();
  Status manifest_error;
  if (frames_to_folder) {
    if (!manifest.frames.empty()) {
      // Also after a failed write (a full disk): the frames that are whole stay usable.
      manifest_error = write_manifest();
    } else {
      if (o.chunk) (void)folder.chunks().Remove(manifest_name);  // the empty list of its start
      remove_if_made();  // nothing in it: leave no folder or manifest behind
    }
  }
  if (!stopped && frame_error.ok() && manifest_error.ok() && !o.video.empty() && !interrupted) {
    frame_error = video.Close();
  }
  progress.Finish();
  result.listed = static_cast<int>(manifest.frames.size());
  result.wall = SecondsSince(t0);
  if (!frame_error.ok() || !manifest_error.ok()) {
    result.exit = ShotExit::kFailure;
    if (!frame_error.ok()) result.error = frame_error.message();
    if (!manifest_error.ok()) {
      const std::string lost = manifest_error.message() + " (the list of the " +
                               std::to_string(result.listed) +
                               " frames written whole is lost: --resume will redo them)";
      if (result.error.empty()) result.error = lost; else result.note = "error: " + lost;
    } else if (result.listed > 0) {
      result.note = manifest_path.string() + " lists the " + std::to_string(result.listed) +
                    " frames written whole: rerun with --resume to go on";
    }
    return result;
  }
  if (interrupted) {
    result.exit = ShotExit::kInterrupted;
    result.signal = signal;
    return result;
  }
  result.note = source_note;
  return result;
}

ShotResult SimulateShot(const Model& model, const SimulateShotOptions& o) {
  ShotResult result;
  result.steps = model.StepCount();
  std::optional<AtomicFile> csv;
  if (!o.csv.empty()) {
    csv.emplace(o.csv);
    if (Status s = csv->Open(); !s.ok()) return Fail(ShotExit::kFailure, s.message());
  }
  std::optional<AtomicFile> contacts_csv;
  if (!o.contacts_csv.empty()) {
    contacts_csv.emplace(o.contacts_csv);
    if (Status s = contacts_csv->Open(); !s.ok()) return Fail(ShotExit::kFailure, s.message());
  }
  std::optional<AtomicFile> events_csv;
  if (!o.events_csv.empty()) {
    events_csv.emplace(o.events_csv);
    if (Status s = events_csv->Open(); !s.ok()) return Fail(ShotExit::kFailure, s.message());
  }
  // The cache, and where the simulation starts: t = 0, or the checkpoint --resume found.
  std::optional<World> world;
  std::optional<FrameSampler> sampler;
  CacheWriter cache;
  if (!o.cache.empty()) {
    std::string scene_bytes;
    if (Status s = ReadRegularFile(o.scene_path, kMaxShotSceneBytes, &scene_bytes); !s.ok()) {
      return Fail(ShotExit::kFailure, "cannot read '" + o.scene_path + "': " + s.message());
    }
    const CacheIdentity identity =
        ShotCacheIdentity(o.build_id, ShotSceneHash(scene_bytes, model), model);
    if (o.resume) {
      CacheCheckpoint from;
      if (Status s = CacheWriter::Resume(o.cache, identity, &cache, &from); !s.ok()) {
        return Fail(ShotExit::kFailure, s.message());
      }
      if (!from.payload.empty()) {
        State state;
        SamplerState sampler_state;
        if (Status s = DecodeShotCheckpoint(from.payload, model, &state, &sampler_state); !s.ok()) {
          return Fail(ShotExit::kFailure, s.Prefixed("cache '" + o.cache + "': ").message());
        }
        world.emplace(model, std::move(state));
        sampler.emplace(*world, std::move(sampler_state));
      }
      result.resumed_from = from.next_frame;
    } else if (Status s = CacheWriter::Create(o.cache, identity, o.checkpoint_every, &cache);
               !s.ok()) {
      return Fail(ShotExit::kFailure, s.message());
    }
  }
  if (!world) {
    world.emplace(model);
    sampler.emplace(*world);
  }
  // The scripts' transitions, streamed to the events CSV with the other rows (flush_rows).
  std::string event_rows = std::string(EventsHeader()) + "\n";
  RowBudget event_budget{"--events-csv", o.events_csv}, contact_budget{"--contacts-csv", o.contacts_csv};
  auto log_transitions = [&]() {
    for (const ScriptLogEntry& e : world->script_log()) {
      if (events_csv) {
        AppendEventRow(*world, e, &event_rows);
        ++event_budget.rows;
      }
      if (o.on_transition) o.on_transition(world->DescribeTransition(e));
    }
  };
  if (world->state().step == 0) log_transitions();  // the scripts' start
  world->SetProfile(o.profile);
  world->SetContactReports(contacts_csv.has_value());
  sampler->SetProfile(o.profile);
  std::string rows;
  Status write_status;
  std::string contact_rows;
  auto flush_rows = [&]() {
    bool ok = true;
    if (csv) ok = std::fwrite(rows.data(), 1, rows.size(), csv->file()) == rows.size();
    if (contacts_csv) {
      ok = std::fwrite(contact_rows.data(), 1, contact_rows.size(), contacts_csv->file()) ==
               contact_rows.size() && ok;
    }
    if (events_csv) {
      ok = std::fwrite(event_rows.data(), 1, event_rows.size(), events_csv->file()) ==
               event_rows.size() && ok;
    }
    rows.clear();
    contact_rows.clear();
    event_rows.clear();
    return ok;
  };
  if (csv) {
    rows = TelemetryHeader();
    rows += '\n';
    AppendTelemetryRows(*world, &rows);
  }
  if (contacts_csv) {
    contact_rows = ContactsHeader();
    contact_rows += '\n';
  }
  const std::int64_t start_step = world->state().step;
  Progress progress(static_cast<long>(result.steps), "steps", o.progress);
  auto stop_signal = [&]() { return o.stop ? o.stop() : 0; };
  std::int64_t last_checkpoint = sampler->state().next_frame;
  // The cache's own interval (a resumed cache keeps the one it was begun with).
  const int every = cache.is_open() ? cache.checkpoint_every() : 0;
  bool stopped = false;
  // After every timestep: telemetry, a checkpoint every checkpoint_every frames.
  auto after_step = [&]() {
    progress.Update(static_cast<long>(world->state().step));
    log_transitions();
    if (csv || contacts_csv || events_csv) {
      PhaseTimer timer(o.profile, Phase::kWrite);
      if (csv) AppendTelemetryRows(*world, &rows);
      if (contacts_csv) contact_budget.rows += AppendContactRows(*world, &contact_rows);
      // The rows the scene cannot bound before the run (contacts, transitions): a limit.
      for (const RowBudget* b : {&event_budget, &contact_budget}) {
        if (b->rows > limits::kMaxCsvRows) {
          write_status = b->Exceeded(world->state().time);
          return false;
        }
      }
      if (rows.size() + contact_rows.size() + event_rows.size() > (1u << 20) && !flush_rows()) {
        write_status = Status::Error("cannot write '" + (csv ? o.csv : o.contacts_csv) +
                                     "': " + std::strerror(errno));
        return false;
      }
    }
    const std::int64_t next = sampler->state().next_frame;
    if (every > 0 && next < model.FrameCount() && next - last_checkpoint >= every) {
      PhaseTimer timer(o.profile, Phase::kWrite);
      write_status = cache.AppendCheckpoint(next, EncodeShotCheckpoint(world->state(), sampler->state()));
      if (!write_status.ok()) return false;
      last_checkpoint = next;
    }
    return stop_signal() == 0;
  };
  const auto t0 = Clock::now();
  if (cache.is_open()) {
    // The frames, into the cache, as the simulation makes them.
    stopped = !sampler->Run(model.FrameCount() - 1, [&](const FrameSnapshot& f) {
      PhaseTimer timer(o.profile, Phase::kWrite);
      write_status = cache.AppendFrame(f);
      if (o.profile) ++o.profile->frames;
      return write_status.ok();
    }, after_step);
  }
  // The timesteps after the last frame (the CSV goes to the end of `duration`).
  while (!stopped && !world->failed() && world->state().step < result.steps) {
    world->Step();
    if (world->failed()) break;  // the guard: no row of the broken state
    if (!after_step()) stopped = true;
  }
  result.wall = SecondsSince(t0);
  progress.Finish();
  result.steps_done = world->state().step - start_step;
  result.time = world->state().time;
  result.contacts_max = world->state().contacts_max;
  if (const int sig = stop_signal(); sig != 0) {
    csv.reset();  // removes the temporary file: no partial CSV is left
    contacts_csv.reset();
    events_csv.reset();
    result.exit = ShotExit::kInterrupted;
    result.signal = sig;
    return result;
  }
  if (!write_status.ok()) return Fail(ShotExit::kFailure, write_status.message());
  if (world->failed()) {
    // The guard: the rows so far are of sound states, and they show the way to the blow-up.
    result.exit = ShotExit::kFailure;
    result.world_failed = true;
    result.error = world->failure();
    if (csv || contacts_csv || events_csv) {
      std::vector<std::string> files;
      for (const std::string* f : {&o.csv, &o.contacts_csv, &o.events_csv}) {
        if (!f->empty()) files.push_back("'" + *f + "'");
      }
      std::string names = files[0];
      for (size_t k = 1; k < files.size(); ++k) {
        names += (k + 1 == files.size() ? " and " : ", ") + files[k];
      }
      const bool written = flush_rows() && (!csv || csv->Commit().ok()) &&
                           (!contacts_csv || contacts_csv->Commit().ok()) &&
                           (!events_csv || events_csv->Commit().ok());
      const bool one = files.size() == 1;
      result.note = written ? names + (one ? " holds" : " hold") + " the steps before it"
                            : names + " could not be written either";
    }
    return result;
  }
  if (cache.is_open()) {
    if (Status s = cache.Finish(); !s.ok()) return Fail(ShotExit::kFailure, s.message());
  }
  if (csv || contacts_csv || events_csv) {
    if (!flush_rows()) {
      return Fail(ShotExit::kFailure, "cannot write '" + (csv ? o.csv : contacts_csv ? o.contacts_csv : o.events_csv) +
                                          "': " + std::strerror(errno));
    }
    for (std::optional<AtomicFile>* f : {&csv, &contacts_csv, &events_csv}) {
      if (!*f) continue;
      if (Status s = (*f)->Commit(); !s.ok()) return Fail(ShotExit::kFailure, s.message());
    }
  }
  result.substeps_capped = world->substeps_capped();
  return result;
}

}  // namespace guidesim
