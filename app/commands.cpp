#include "app/commands.h"

#include <algorithm>
#include <atomic>
#include <charconv>
#include <csignal>
#include <cstring>
#include <map>
#include <optional>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "app/manifest.h"
#include "core/atomic_file.h"
#include "core/regular_file.h"
#include "core/progress.h"
#include "io/frame_writer.h"
#include "io/png.h"
#include "io/video.h"
#include "render/renderer.h"
#include "scene/loader.h"
#include "sim/frames.h"
#include "sim/mass.h"
#include "sim/telemetry.h"
#include "sim/world.h"
#include "guidesim/version.h"

namespace guidesim {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// render hashes the scene file's bytes for the manifest; the file has been loaded already,
// this only bounds the read should it have grown since.
constexpr std::uint64_t kMaxSceneBytesToHash = std::uint64_t{256} << 20;  // 256 MiB

double SecondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Loads the scene; prints its warnings to stderr; on errors prints them all to stderr and
// returns nullopt.
// Mesh files are looked for in the scene's folder, then in `assets`, then in GUIDESIM_ASSETS.
std::optional<Model> LoadOrReport(const std::string& path, const std::vector<std::string>& assets) {
  LoadOptions options;
  options.asset_dirs = assets;
  if (const char* env = std::getenv("GUIDESIM_ASSETS")) {
    for (std::string& dir : AssetPathFolders(env)) options.asset_dirs.push_back(std::move(dir));
  }
  LoadResult r = LoadScene(path, options);
  std::cerr << r.diagnostics.FormatWarnings();
  if (!r.model) {
    std::cerr << r.diagnostics.Format();
    return std::nullopt;
  }
  return std::move(r.model);
}

// Timesteps needed to reach the end of the animation: the first step count whose time is at
// or past `duration` (the last frame's time is never later than that). Model::StepCount:
// computed in double and saturated; a loaded model has at most limits::kMaxTimesteps.
std::int64_t StepCount(const Model& m) { return m.StepCount(); }

const char* ShapeName(ShapeKind k) {
  switch (k) {
    case ShapeKind::kSphere: return "sphere";
    case ShapeKind::kBox: return "box";
    case ShapeKind::kCapsule: return "capsule";
    case ShapeKind::kCylinder: return "cylinder";
    case ShapeKind::kPlane: return "plane";
    case ShapeKind::kMesh: return "mesh";
    case ShapeKind::kCompound: return "compound";
  }
  return "?";
}

std::string Num(double v) {
  std::string s;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  s = buf;
  return s;
}

std::string Vec(const Vec3& v) { return "[" + Num(v.x()) + ", " + Num(v.y()) + ", " + Num(v.z()) + "]"; }

}  // namespace

// "A:B", "A" (that frame only), "A:" (A to the last), ":B" (0 to B) -> first, last; both
// within [0, count).
bool ParseFrameRange(const std::string& text, int count, int* first, int* last,
                     std::string* error) {
  const size_t colon = text.find(':');
  auto parse = [](std::string_view s, int* out) {
    const auto r = std::from_chars(s.data(), s.data() + s.size(), *out);
    return r.ec == std::errc() && r.ptr == s.data() + s.size() && !s.empty();
  };
  const std::string_view all(text);
  const std::string_view a = colon == std::string::npos ? all : all.substr(0, colon);
  const std::string_view b = colon == std::string::npos ? all : all.substr(colon + 1);
  bool ok = !a.empty() || !b.empty();  // not "" or ":" alone
  if (ok) ok = a.empty() ? (*first = 0, true) : parse(a, first);
  if (ok) ok = b.empty() ? (*last = count - 1, true) : parse(b, last);
  if (!ok) {
    *error = "--frames: expected A:B, A, A: or :B with whole numbers, got '" + text + "'";
    return false;
  }
  if (*first < 0 || *first > *last || *last >= count) {
    *error = "--frames: " + text + " is outside the scene's frames 0:" + std::to_string(count - 1) +
             " (A <= B required)";
    return false;
  }
  return true;
}

std::string DefaultOutputFolder(const std::string& name, fs::path* dir) {
  // Defence in depth (the scene reader checks names too): out/NAME must be a folder inside
  // out/, so NAME is one plain path component.
  bool plain = !name.empty() && name != "." && name != "..";
  for (const char c : name) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '/' || c == '\\' || u < 0x20 || u == 0x7f) plain = false;
  }
  if (!plain) {
    return "the scene's name '" + name +
           "' cannot be a folder under out/ (it must be one path component: no '/', '\\' or "
           "control characters, not '.' or '..'): choose the output folder with -o";
  }
  *dir = fs::path("out") / name;
  return {};
}

namespace {

// Set by SIGINT or SIGTERM (the signal's number): the render stops after the current frame,
// the simulation after the current step.
std::atomic<int> g_signal{0};
extern "C" void OnStopSignal(int sig) { g_signal = sig; }

// SIGINT and SIGTERM set g_signal while this lives; the previous handlers come back after.
class StopSignals {
 public:
  StopSignals() {
    g_signal = 0;
    struct sigaction action {};
    action.sa_handler = OnStopSignal;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, &int_);
    sigaction(SIGTERM, &action, &term_);
  }
  ~StopSignals() {
    sigaction(SIGINT, &int_, nullptr);
    sigaction(SIGTERM, &term_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction int_ {}, term_ {};
};

const char* SignalName(int sig) { return sig == SIGTERM ? "SIGTERM" : "SIGINT"; }

// "paths,targets" -> overlays; "none" or "" -> no overlays.
bool ParseOverlays(const std::string& text, std::vector<Overlay>* out, std::string* error) {
  out->clear();
  if (text.empty() || text == "none") return true;
  size_t start = 0;
  while (start <= text.size()) {
    const size_t comma = std::min(text.find(',', start), text.size());
    const std::string name = text.substr(start, comma - start);
    Overlay o;
    if (name == "paths") o = Overlay::kPaths;
    else if (name == "targets") o = Overlay::kTargets;
    else if (name == "trails") o = Overlay::kTrails;
    else if (name == "forces") o = Overlay::kForces;
    else if (name == "contacts") o = Overlay::kContacts;
    else {
      *error = "--overlay: unknown overlay '" + name +
               "' (expected paths, targets, trails, forces, contacts or none)";
      return false;
    }
    if (std::find(out->begin(), out->end(), o) == out->end()) out->push_back(o);
    start = comma + 1;
  }
  return true;
}

// Collects the overlays of the current frame: paths (sampled once), targets, trails (one
// point per frame), forces (arrows of 1 m at max_force) and touching contacts.
class OverlayBuilder {
 public:
  explicit OverlayBuilder(const World& world) : world_(world) {
    const Model& m = world.model();
    for (size_t i = 0; i < m.bodies.size(); ++i) {
      const CardinalSpline* path = world.path(i);
      if (!path) continue;
      guided_.push_back(i);
      std::vector<Vec3> line;
      const double end = path->MaxParam();
      const int samples = static_cast<int>(std::ceil(end * 32));
      for (int k = 0; k <= samples; ++k) line.push_back(path->Eval(end * k / samples));
      data_.paths.push_back(std::move(line));
    }
    data_.trails.resize(guided_.size());
    history_.resize(guided_.size());
    Step();
  }

  // After every timestep (so trails start at t = 0 whatever frames are written).
  void Step() {
    for (size_t k = 0; k < guided_.size(); ++k) {
      if (world_.state().bodies[guided_[k]].active) {
        history_[k].push_back(world_.OriginPosition(guided_[k]));
      }
    }
  }

  const OverlayData& Frame(const std::vector<BodyPose>& poses) {
    const State& s = world_.state();
    data_.targets.clear();
    data_.forces.clear();
    data_.contacts.clear();
    for (size_t k = 0; k < guided_.size(); ++k) {
      const size_t i = guided_[k];
      if (!s.bodies[i].active) continue;
      const GuidanceState& g = s.guidance[i];
      data_.targets.push_back(g.target);
      data_.trails[k] = history_[k];
      data_.trails[k].push_back(poses[i].position);
      const double max_force = world_.model().bodies[i].translation->max_force;
      data_.forces.push_back({poses[i].position, g.force / max_force});
    }
    for (const Contact& c : world_.contacts()) {
      if (c.separation > 0.005) continue;  // speculative contacts still apart
      data_.contacts.push_back({0.5 * (c.point_a + c.point_b), 0.25 * c.normal});
    }
    return data_;
  }

 private:
  const World& world_;
  std::vector<size_t> guided_;
  std::vector<std::vector<Vec3>> history_;  // per guided body, one point per timestep
  OverlayData data_;
};

}  // namespace

int RunCheck(const CheckArgs& args) {
  const std::optional<Model> model = LoadOrReport(args.scene, args.assets);
  if (!model) return kExitUsage;
  const Model& m = *model;
  std::cout << "scene: " << m.name << " (" << m.file << ") is valid\n";
  std::cout << "duration: " << Num(m.duration) << " s, timestep " << Num(m.timestep) << " s x "
            << m.substeps << " substeps, " << StepCount(m) << " steps\n";
  std::cout << "frames: " << m.FrameCount() << " (0:" << m.FrameCount() - 1 << ") at "
            << Num(m.fps) << " fps, " << m.render.width << "x" << m.render.height << ", "
            << m.render.samples << "x multisampling\n";
  std::cout << "bodies: " << m.bodies.size() << "\n";
  int actuators = 0;
  for (const Body& b : m.bodies) {
    std::cout << "  " << b.name << ": " << (b.is_static ? "static " : "dynamic ")
              << ShapeName(b.shape.kind);
    if (!b.is_static) {
      std::cout << ", mass " << Num(BodyMassProperties(b).mass) << " kg";
    }
    if (b.shape.kind != ShapeKind::kPlane) std::cout << ", at " << Vec(b.position);
    std::cout << "\n";
    actuators += (b.translation ? 1 : 0) + (b.rotation_actuator ? 1 : 0);
  }
  std::cout << "actuators: " << actuators << "\n";
  for (const Body& b : m.bodies) {
    if (b.translation) {
      std::cout << "  " << b.name << ": translation, " << b.translation->keys.size()
                << " keys, max_force " << Num(b.translation->max_force) << " N\n";
    }
    if (b.rotation_actuator) {
      std::cout << "  " << b.name << ": rotation, " << b.rotation_actuator->keys.size()
                << " keys, max_torque " << Num(b.rotation_actuator->max_torque) << " N m\n";
    }
  }
  std::cout << "joints: " << m.joints.size() << "\n";
  for (const Joint& j : m.joints) {
    const char* type = j.type == JointType::kHinge ? "hinge" : j.type == JointType::kBall ? "ball" : "fixed";
    std::cout << "  " << type << ": " << m.bodies[static_cast<size_t>(j.bodies[0])].name << " - "
              << m.bodies[static_cast<size_t>(j.bodies[1])].name << "\n";
  }
  return kExitOk;
}

int RunSimulate(const SimulateArgs& args) {
  const std::optional<Model> model = LoadOrReport(args.scene, args.assets);
  if (!model) return kExitUsage;
  if (!args.csv.empty()) {
    // Bad input (a CSV of gigabytes), found before anything is written.
    if (const std::optional<Diagnostic> d = CheckCsvRows(*model)) {
      std::cerr << FormatDiagnostic(*d) << "\n";
      return kExitUsage;
    }
  }
  // Ctrl-C or SIGTERM stops after the current step and removes the CSV's temporary file.
  StopSignals stop_signals;
  std::optional<AtomicFile> csv;
  if (!args.csv.empty()) {
    csv.emplace(args.csv);
    if (std::string e = csv->Open(); !e.empty()) {
      std::cerr << "guidesim: error: " << e << "\n";
      return kExitFailure;
    }
  }
  World world(*model);
  std::string rows;
  auto flush_rows = [&]() -> bool {
    if (!csv) return true;
    const bool ok = std::fwrite(rows.data(), 1, rows.size(), csv->file()) == rows.size();
    rows.clear();
    return ok;
  };
  if (csv) {
    rows = TelemetryHeader();
    rows += '\n';
    AppendTelemetryRows(world, &rows);
  }
  const std::int64_t steps = StepCount(*model);
  Progress progress(static_cast<long>(steps), "steps", !args.quiet && Progress::StderrIsTerminal());
  const auto t0 = Clock::now();
  std::int64_t done = 0;
  for (; done < steps && g_signal == 0; ++done) {
    world.Step();
    if (world.failed()) break;  // the guard: no row of the broken state
    progress.Update(static_cast<long>(done + 1));
    if (csv) {
      AppendTelemetryRows(world, &rows);
      if (rows.size() > (1u << 20) && !flush_rows()) break;
    }
  }
  const double wall = SecondsSince(t0);
  progress.Finish();
  if (const int sig = g_signal; sig != 0) {
    csv.reset();  // removes the temporary file: no partial CSV is left
    std::fprintf(stderr, "guidesim simulate: interrupted (%s) after %lld of %lld steps%s\n",
                 SignalName(sig), static_cast<long long>(done), static_cast<long long>(steps),
                 args.csv.empty() ? "" : ("; '" + args.csv + "' not written").c_str());
    return 128 + sig;  // 130 for SIGINT, 143 for SIGTERM, as shells report them
  }
  if (world.failed()) {
    // The guard: the rows so far are of sound states, and they show the way to the blow-up.
    std::string kept;
    if (csv) {
      const bool written = flush_rows() && csv->Commit().empty();
      kept = written ? "; '" + args.csv + "' holds the steps before it"
                     : "; '" + args.csv + "' could not be written either";
    }
    std::fprintf(stderr, "guidesim simulate: error: %s (after %lld of %lld steps%s)\n",
                 world.failure().c_str(), static_cast<long long>(done),
                 static_cast<long long>(steps), kept.c_str());
    return kExitFailure;
  }
  if (csv) {
    if (!flush_rows()) {
      std::cerr << "guidesim: error: cannot write '" << args.csv << "': " << std::strerror(errno)
                << "\n";
      return kExitFailure;
    }
    if (std::string e = csv->Commit(); !e.empty()) {
      std::cerr << "guidesim: error: " << e << "\n";
      return kExitFailure;
    }
  }
  // The summary line every run ends with; --stats adds its line last.
  std::printf("simulated %lld steps (%.3g s of animation) in %.2f s (%.1f steps/s)\n",
              static_cast<long long>(steps), world.state().time, wall,
              wall > 0 ? static_cast<double>(steps) / wall : 0.0);
  if (args.stats) {
    char line[256];
    std::snprintf(line, sizeof line, "stats: steps=%lld wall_s=%.6f ms_per_step=%.6f contacts_max=%d",
                  static_cast<long long>(steps), wall,
                  steps > 0 ? 1000.0 * wall / static_cast<double>(steps) : 0.0,
                  world.state().contacts_max);
    std::fflush(stdout);
    std::cout << line << "\n";
  }
  return kExitOk;
}

int RunRender(const RenderArgs& args) {
  const std::optional<Model> model = LoadOrReport(args.scene, args.assets);
  if (!model) return kExitUsage;
  const Model& m = *model;
  int first = 0, last = m.FrameCount() - 1;
  if (!args.frames.empty()) {
    std::string error;
    if (!ParseFrameRange(args.frames, m.FrameCount(), &first, &last, &error)) {
      std::cerr << "guidesim render: error: " << error << "\n";
      return kExitUsage;
    }
  }
  if (!args.video.empty() && !VideoWriter::SupportedExtension(args.video)) {
    std::cerr << "guidesim render: error: --video: expected a .mp4, .webm or .gif file, got '"
              << args.video << "'\n";
    return kExitUsage;
  }
  if (args.no_frames && args.video.empty()) {
    std::cerr << "guidesim render: error: --no-frames needs --video (it would write nothing)\n";
    return kExitUsage;
  }
  RenderOptions options = RenderOptions::FromModel(m);
  if (args.width) options.width = *args.width;
  if (args.height) options.height = *args.height;
  if (args.samples) options.samples = *args.samples;
  if (args.overlay) {
    std::string error;
    if (!ParseOverlays(*args.overlay, &options.overlays, &error)) {
      std::cerr << "guidesim render: error: " << error << "\n";
      return kExitUsage;
    }
  }

  // The output folder must exist and be writable before any work is done; with --no-frames
  // nothing goes into it, and it is not made.
  fs::path dir(args.output);
  if (args.output.empty()) {
    if (std::string e = DefaultOutputFolder(m.name, &dir); !e.empty()) {
      std::cerr << "guidesim render: error: " << e << "\n";
      return kExitUsage;
    }
  }
  if (!args.video.empty()) {
    if (std::string e = VideoWriter::CheckFolder(args.video); !e.empty()) {
      std::cerr << "guidesim render: error: " << e << "\n";
      return kExitFailure;
    }
  }
  const bool frames_to_folder = !args.no_frames;
  FolderLock lock;  // one render at a time in a folder
  fs::path made;    // the topmost folder this run creates (empty: dir existed)
  if (frames_to_folder) {
    std::error_code ec;
    for (fs::path p = dir; !p.empty() && !fs::exists(fs::symlink_status(p, ec)); p = p.parent_path()) {
      made = p;
      if (p == p.parent_path()) break;
    }
    fs::create_directories(dir, ec);
    if (ec) {
      std::cerr << "guidesim render: error: cannot create output folder '" << dir.string()
                << "': " << ec.message() << "\n";
      return kExitFailure;
    }
    AtomicFile probe((dir / ".guidesim-write-test").string());
    if (std::string e = probe.Open(); !e.empty()) {
      std::cerr << "guidesim render: error: output folder '" << dir.string()
                << "' is not writable: " << e << "\n";
      return kExitFailure;
    }
    if (std::string e = lock.Acquire(dir.string()); !e.empty()) {
      std::cerr << "guidesim render: error: " << e << "\n";
      return kExitFailure;
    }
  }
  // Nothing was written: remove the folders this run made.
  auto remove_if_made = [&]() {
    if (made.empty()) return;
    lock.Release(/*remove_file=*/true);
    for (fs::path p = dir;; p = p.parent_path()) {
      std::error_code ec;
      fs::remove(p, ec);  // only if empty
      if (p == made || p.empty() || p == p.parent_path()) break;
    }
  };

  // The folder's manifest: what shot its frames belong to.
  Manifest manifest;
  {
    std::string scene_bytes;
    if (std::string why = ReadRegularFile(args.scene, kMaxSceneBytesToHash, &scene_bytes);
        !why.empty()) {
      std::cerr << "guidesim render: error: cannot read '" << args.scene << "': " << why << "\n";
      remove_if_made();
      return kExitFailure;
    }
    manifest.version = kVersion;
    manifest.scene_hash = HashHex(Fnv1a64(scene_bytes.data(), scene_bytes.size()));
    manifest.fps = m.fps;
    manifest.width = options.width;
    manifest.height = options.height;
    manifest.samples = options.samples;
    manifest.frame_count = m.FrameCount();
  }
  const fs::path manifest_path = dir / "manifest.json";
  std::map<std::string, std::string> existing;  // frames kept by --resume
  if (std::error_code ec; frames_to_folder && fs::exists(fs::status(manifest_path, ec))) {
    std::string text;
    std::string read_error = ReadRegularFile(manifest_path.string(), kMaxManifestBytes, &text);
    if (!read_error.empty()) {
      read_error = "cannot read '" + manifest_path.string() + "': " + read_error;
    }
    if (!fs::is_regular_file(fs::status(manifest_path, ec))) {
      // A folder, FIFO or device: neither readable nor replaceable (read without blocking).
      std::cerr << "guidesim render: error: " << read_error
                << ": remove it, or choose another -o\n";
      return kExitFailure;
    }
    Manifest old;
    std::string why = read_error;
    const bool parsed = read_error.empty() && Manifest::FromJson(text, &old, &why);
    if ((!parsed || !old.SameShot(manifest)) && !args.force) {
      std::cerr << "guidesim render: error: output folder '" << dir.string()
                << "' holds frames of another shot (different scene, guidesim version, fps, "
                   "size or samples"
                << (parsed ? "" : "; " + why)
                << "): use --force to overwrite it, or choose another -o\n";
      return kExitFailure;
    }
    if (parsed && old.SameShot(manifest) && args.resume && args.video.empty()) {
      existing = old.frames;
    }
  }
  auto write_manifest = [&]() { return WriteFileAtomically(manifest_path.string(), manifest.ToJson()); };

  std::string error;
  VideoWriter video;
  if (!args.video.empty()) {
    error = video.Open(args.video, options.width, options.height, m.fps);
    if (!error.empty()) {
      std::cerr << "guidesim render: error: " << error << "\n";
      remove_if_made();
      return kExitFailure;
    }
  }
  std::unique_ptr<Renderer> renderer = Renderer::Create(m, options, &error);
  if (!renderer) {
    std::cerr << "guidesim render: error: " << error << "\n";
    remove_if_made();
    return kExitFailure;
  }
  World world(m);
  OverlayBuilder overlay(world);
  Image image;
  int written = 0;  // frames rendered (into PNG files, the video or both) by this run
  int kept = 0;     // frames kept by --resume
  Progress progress(last - first + 1, "frames", !args.quiet && Progress::StderrIsTerminal());
  const auto t0 = Clock::now();
  // Simulation and rendering here; encoding and writing on the writer's threads, overlapping.
  FrameWriter writer(args.encode_threads);
  // The manifest lists only frames whole on disk: those the writer has finished.
  std::map<std::string, std::string> submitted;  // file name -> state hash, being written
  auto collect_written = [&]() {
    for (const std::string& path : writer.TakeWritten()) {
      const std::string name = fs::path(path).filename().string();
      if (auto it = submitted.find(name); it != submitted.end()) {
        manifest.frames[name] = it->second;
        submitted.erase(it);
      }
    }
  };
  std::optional<StopSignals> stop_signals(std::in_place);  // Ctrl-C, SIGTERM
  const bool ok = RunFrames(world, first, last, [&](int i, const std::vector<BodyPose>& poses) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05d.png", i);
    const std::string state_hash = HashHex(HashPoses(poses));
    if (auto it = existing.find(name); it != existing.end() && it->second == state_hash) {
      Image old;  // --resume: the file must be a valid PNG of the right size
      if (ReadPng((dir / name).string(), &old).empty() && old.width == options.width &&
          old.height == options.height) {
        manifest.frames[name] = state_hash;
        renderer->AdvanceCamera(poses);  // a smoothed follow camera sees every frame
        ++kept;
        progress.Update(written + kept);
        return g_signal == 0;
      }
    }
    if (!options.overlays.empty()) renderer->SetOverlay(overlay.Frame(poses));
    if (!renderer->Render(poses, &image, &error)) return false;
    if (!args.video.empty()) {
      error = video.Write(image);
      if (!error.empty()) return false;
    }
    // Moved, not copied: the renderer makes a new buffer for the next frame.
    if (frames_to_folder) {
      submitted[name] = state_hash;
      if (!writer.Submit((dir / name).string(), std::move(image))) return false;
    }
    ++written;
    progress.Update(written + kept);
    if (frames_to_folder && written % 25 == 0) {
      collect_written();
      error = write_manifest();
      if (!error.empty()) return false;
    }
    return g_signal == 0;  // Ctrl-C or SIGTERM: stop after this frame
  }, [&](const World&) {
    if (!options.overlays.empty()) overlay.Step();
    return true;
  }, [&](int, const std::vector<BodyPose>& poses) {
    renderer->AdvanceCamera(poses);  // frames before --frames A: the camera still moves
  });
  const int stop_signal = g_signal;
  stop_signals.reset();
  const bool interrupted = stop_signal != 0;
  // Errors: of the frames (rendering, the video, a PNG), then of the manifest.
  std::string frame_error = writer.Finish();
  if (frame_error.empty() && !ok && !interrupted) frame_error = error;
  // The guard stopped the world: the frames before the blow-up are sound and kept.
  if (frame_error.empty() && world.failed()) frame_error = world.failure();
  collect_written();
  std::string manifest_error;
  if (frames_to_folder) {
    if (!manifest.frames.empty()) {
      // Also after a failed write (a full disk): the frames that are whole stay usable.
      manifest_error = write_manifest();
    } else {
      remove_if_made();  // nothing in it: leave no folder or manifest behind
    }
  }
  if (ok && frame_error.empty() && manifest_error.empty() && !args.video.empty() && !interrupted) {
    frame_error = video.Close();
  }
  progress.Finish();
  const int listed = static_cast<int>(manifest.frames.size());
  if (!frame_error.empty() || !manifest_error.empty()) {
    if (!frame_error.empty()) std::cerr << "guidesim render: error: " << frame_error << "\n";
    if (!manifest_error.empty()) {
      std::cerr << "guidesim render: error: " << manifest_error << " (the list of the " << listed
                << " frames written whole is lost: --resume will redo them)\n";
    } else if (listed > 0) {
      std::cerr << "guidesim render: " << manifest_path.string() << " lists the " << listed
                << " frames written whole: rerun with --resume to go on\n";
    }
    return kExitFailure;
  }
  if (interrupted) {
    if (listed > 0) {
      std::fprintf(stderr,
                   "guidesim render: interrupted (%s) after %d frames (%d written, %d kept by "
                   "--resume); %s is valid: rerun with --resume to go on\n",
                   SignalName(stop_signal), written + kept, written, kept,
                   manifest_path.string().c_str());
    } else {
      std::fprintf(stderr, "guidesim render: interrupted (%s) after %d frames%s\n",
                   SignalName(stop_signal), written + kept,
                   frames_to_folder ? ": no frame was written" : "; no video was written");
    }
    return 128 + stop_signal;  // 130 for SIGINT, 143 for SIGTERM, as shells report them
  }
  const double wall = SecondsSince(t0);
  const double fps = wall > 0 ? written / wall : 0.0;
  if (args.no_frames) {
    std::printf("wrote %s (%d frames) in %.2f s (%.2f fps)\n", args.video.c_str(), written, wall,
                fps);
  } else {
    std::printf("wrote %d frames%s (frame_%05d.png .. frame_%05d.png) to %s%s%s in %.2f s "
                "(%.2f fps)\n",
                written, kept ? (", kept " + std::to_string(kept) + " by --resume").c_str() : "",
                first, last, dir.string().c_str(), args.video.empty() ? "" : " and ",
                args.video.c_str(), wall, fps);
  }
  return kExitOk;
}

}  // namespace guidesim
