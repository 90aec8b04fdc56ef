#include "app/commands.h"

#include <algorithm>
#include <atomic>
#include <charconv>
#include <csignal>
#include <fstream>
#include <sstream>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "app/manifest.h"
#include "core/atomic_file.h"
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

double SecondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Loads the scene; on errors prints them all to stderr and returns nullopt.
std::optional<Model> LoadOrReport(const std::string& path) {
  LoadResult r = LoadScene(path);
  if (!r.model) {
    std::cerr << r.diagnostics.Format();
    return std::nullopt;
  }
  return std::move(r.model);
}

// Timesteps needed to reach the end of the animation: the first step count whose time is at
// or past `duration` (the last frame's time is never later than that).
std::int64_t StepCount(const Model& m) {
  return static_cast<std::int64_t>(std::ceil(m.duration / m.timestep - 1e-9));
}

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

// "A:B" -> first, last; both within [0, count).
bool ParseFrameRange(const std::string& text, int count, int* first, int* last,
                     std::string* error) {
  const size_t colon = text.find(':');
  auto parse = [](std::string_view s, int* out) {
    const auto r = std::from_chars(s.data(), s.data() + s.size(), *out);
    return r.ec == std::errc() && r.ptr == s.data() + s.size() && !s.empty();
  };
  if (colon == std::string::npos || !parse(std::string_view(text).substr(0, colon), first) ||
      !parse(std::string_view(text).substr(colon + 1), last)) {
    *error = "--frames: expected A:B with whole numbers, got '" + text + "'";
    return false;
  }
  if (*first < 0 || *first > *last || *last >= count) {
    *error = "--frames: " + text + " is outside the scene's frames 0:" + std::to_string(count - 1) +
             " (A <= B required)";
    return false;
  }
  return true;
}

// Set by SIGINT: the render stops after the current frame.
std::atomic<bool> g_interrupted{false};
extern "C" void OnInterrupt(int) { g_interrupted = true; }

std::string ReadWholeFile(const fs::path& p, bool* ok) {
  std::ifstream in(p, std::ios::binary);
  *ok = static_cast<bool>(in);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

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
  const std::optional<Model> model = LoadOrReport(args.scene);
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
  const std::optional<Model> model = LoadOrReport(args.scene);
  if (!model) return kExitUsage;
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
  for (std::int64_t s = 0; s < steps; ++s) {
    world.Step();
    progress.Update(static_cast<long>(s + 1));
    if (csv) {
      AppendTelemetryRows(world, &rows);
      if (rows.size() > (1u << 20) && !flush_rows()) break;
    }
  }
  const double wall = SecondsSince(t0);
  progress.Finish();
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
  if (args.stats) {
    char line[256];
    std::snprintf(line, sizeof line, "stats: steps=%lld wall_s=%.6f ms_per_step=%.6f contacts_max=%d",
                  static_cast<long long>(steps), wall,
                  steps > 0 ? 1000.0 * wall / static_cast<double>(steps) : 0.0,
                  world.state().contacts_max);
    std::cout << line << "\n";
  } else {
    std::printf("simulated %lld steps (%.3g s of animation) in %.2f s (%.1f steps/s)\n",
                static_cast<long long>(steps), world.state().time, wall,
                wall > 0 ? static_cast<double>(steps) / wall : 0.0);
  }
  return kExitOk;
}

int RunRender(const RenderArgs& args) {
  const std::optional<Model> model = LoadOrReport(args.scene);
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

  // The output folder must exist and be writable before any work is done.
  const fs::path dir = args.output.empty() ? fs::path("out") / m.name : fs::path(args.output);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) {
    std::cerr << "guidesim render: error: cannot create output folder '" << dir.string()
              << "': " << ec.message() << "\n";
    return kExitFailure;
  }
  {
    AtomicFile probe((dir / ".guidesim-write-test").string());
    if (std::string e = probe.Open(); !e.empty()) {
      std::cerr << "guidesim render: error: output folder '" << dir.string()
                << "' is not writable: " << e << "\n";
      return kExitFailure;
    }
  }

  // The folder's manifest: what shot its frames belong to.
  Manifest manifest;
  {
    bool read = false;
    const std::string scene_bytes = ReadWholeFile(args.scene, &read);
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
  if (fs::exists(manifest_path)) {
    bool read = false;
    Manifest old;
    std::string why;
    const std::string text = ReadWholeFile(manifest_path, &read);
    const bool parsed = read && Manifest::FromJson(text, &old, &why);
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
      return kExitFailure;
    }
  }
  std::unique_ptr<Renderer> renderer = Renderer::Create(m, options, &error);
  if (!renderer) {
    std::cerr << "guidesim render: error: " << error << "\n";
    return kExitFailure;
  }
  World world(m);
  OverlayBuilder overlay(world);
  Image image;
  int written = 0;
  Progress progress(last - first + 1, "frames", !args.quiet && Progress::StderrIsTerminal());
  const auto t0 = Clock::now();
  // Simulation and rendering here; encoding and writing on the writer's threads, overlapping.
  FrameWriter writer(args.encode_threads);
  int skipped = 0;
  g_interrupted = false;
  struct sigaction action {}, previous {};
  action.sa_handler = OnInterrupt;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, &previous);
  const bool ok = RunFrames(world, first, last, [&](int i, const std::vector<BodyPose>& poses) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05d.png", i);
    const std::string state_hash = HashHex(HashPoses(poses));
    if (auto it = existing.find(name); it != existing.end() && it->second == state_hash) {
      Image kept;  // --resume: the file must be a valid PNG of the right size
      if (ReadPng((dir / name).string(), &kept).empty() && kept.width == options.width &&
          kept.height == options.height) {
        manifest.frames[name] = state_hash;
        ++skipped;
        ++written;
        progress.Update(written);
        return !g_interrupted;
      }
    }
    if (!options.overlays.empty()) renderer->SetOverlay(overlay.Frame(poses));
    if (!renderer->Render(poses, &image, &error)) return false;
    if (!args.video.empty()) {
      error = video.Write(image);
      if (!error.empty()) return false;
    }
    // Moved, not copied: the renderer makes a new buffer for the next frame.
    if (!args.no_frames && !writer.Submit((dir / name).string(), std::move(image))) return false;
    manifest.frames[name] = state_hash;
    ++written;
    progress.Update(written);
    if (written % 25 == 0) {
      error = write_manifest();
      if (!error.empty()) return false;
    }
    return !g_interrupted;  // Ctrl-C: stop after this frame
  }, [&](const World&) {
    if (!options.overlays.empty()) overlay.Step();
    return true;
  });
  sigaction(SIGINT, &previous, nullptr);
  std::string write_error = writer.Finish();
  if (write_error.empty() && !args.no_frames) write_error = write_manifest();
  const bool interrupted = g_interrupted;
  if (ok && write_error.empty() && !args.video.empty() && !interrupted) write_error = video.Close();
  progress.Finish();
  if (interrupted && write_error.empty()) {
    std::fprintf(stderr,
                 "guidesim render: interrupted after %d frames; %s is valid: rerun with --resume "
                 "to go on\n",
                 written, manifest_path.string().c_str());
    return 130;  // 128 + SIGINT, as shells report it
  }
  if ((!ok && !interrupted) || !write_error.empty()) {
    std::cerr << "guidesim render: error: " << (write_error.empty() ? error : write_error) << "\n";
    return kExitFailure;
  }
  const double wall = SecondsSince(t0);
  const double fps = wall > 0 ? written / wall : 0.0;
  if (args.no_frames) {
    std::printf("wrote %s (%d frames) in %.2f s (%.2f fps)\n", args.video.c_str(), written, wall,
                fps);
  } else {
    std::printf("wrote %d frames (frame_%05d.png .. frame_%05d.png) to %s%s%s in %.2f s "
                "(%.2f fps)%s\n",
                written, first, last, dir.string().c_str(), args.video.empty() ? "" : " and ",
                args.video.c_str(), wall, fps,
                skipped ? (", " + std::to_string(skipped) + " kept by --resume").c_str() : "");
  }
  return kExitOk;
}

}  // namespace guidesim
