#include "app/commands.h"

#include "app/common.h"

#include <algorithm>
#include <atomic>
#include <charconv>
#include <climits>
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

#include "cache/cache.h"
#include "core/atomic_file.h"
#include "core/regular_file.h"
#include "core/progress.h"
#include "io/png.h"
#include "io/video.h"
#include "core/hash.h"
#include "core/profile.h"
#include "render/renderer.h"
#include "shot/compare.h"
#include "shot/shot_folder.h"
#include "shot/shot.h"
#include "scene/loader.h"
#include "sim/advice.h"
#include "sim/flesh_contacts.h"
#include "sim/mass.h"
#include "guidesim/version.h"

namespace guidesim {
namespace {

namespace fs = std::filesystem;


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
  // A whole number; one past the range of a long long is kept as its limit (outside any shot).
  auto parse = [](std::string_view s, long long* out) {
    const auto r = std::from_chars(s.data(), s.data() + s.size(), *out);
    if (r.ec == std::errc::result_out_of_range) *out = s[0] == '-' ? LLONG_MIN : LLONG_MAX;
    return r.ec != std::errc::invalid_argument && r.ptr == s.data() + s.size() && !s.empty();
  };
  long long a_value = 0, b_value = count - 1;
  const std::string_view all(text);
  const std::string_view a = colon == std::string::npos ? all : all.substr(0, colon);
  const std::string_view b = colon == std::string::npos ? all : all.substr(colon + 1);
  bool ok = !a.empty() || !b.empty();  // not "" or ":" alone
  if (ok && !a.empty()) ok = parse(a, &a_value);
  if (ok && !b.empty()) ok = parse(b, &b_value);
  if (!ok) {
    *error = "--frames: expected A:B, A, A: or :B with whole numbers, got '" + text + "'";
    return false;
  }
  if (a_value < 0 || a_value > b_value || b_value >= count) {
    *error = "--frames: " + text + " is outside the scene's frames 0:" + std::to_string(count - 1) +
             " (A <= B required)";
    return false;
  }
  *first = static_cast<int>(a_value);
  *last = static_cast<int>(b_value);
  return true;
}

namespace {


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

}  // namespace

int RunCheck(const CheckArgs& args) {
  const std::optional<Model> model = LoadOrReport(args.scene, args.assets);
  if (!model) return kExitUsage;
  const Model& m = *model;
  std::cout << "scene: " << m.name << " (" << m.file << ") is valid\n";
  std::cout << "duration: " << Num(m.duration) << " s, timestep " << Num(m.timestep) << " s x "
            << m.substeps << " substeps, " << m.StepCount() << " steps\n";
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
    const auto off = [](bool enabled) { return enabled ? "" : ", disabled until a script enables it"; };
    if (b.translation) {
      std::cout << "  " << b.name << ": translation, " << b.translation->keys.size()
                << " keys, max_force " << Num(b.translation->max_force) << " N"
                << off(b.translation->enabled) << "\n";
    }
    if (b.rotation_actuator && b.rotation_actuator->face_path) {
      std::cout << "  " << b.name << ": rotation, facing along its path (face_path), max_torque "
                << Num(b.rotation_actuator->max_torque) << " N m\n";
    } else if (b.rotation_actuator) {
      std::cout << "  " << b.name << ": rotation, " << b.rotation_actuator->keys.size()
                << " keys, max_torque " << Num(b.rotation_actuator->max_torque) << " N m"
                << (b.rotation_actuator->sync == RotationSync::kTranslation
                        ? ", in step with the translation (sync: translation)"
                        : "")
                << off(b.rotation_actuator->enabled) << "\n";
    }
  }
  if (!m.sync_groups.empty()) {
    std::cout << "sync groups: " << m.sync_groups.size() << "\n";
    for (const SyncGroup& g : m.sync_groups) {
      std::cout << "  " << g.name << ": tolerance " << Num(g.tolerance) << " key units;";
      for (size_t k = 0; k < g.members.size(); ++k) {
        const SyncMember& mem = g.members[k];
        std::cout << (k ? ", " : " ") << m.bodies[static_cast<size_t>(mem.actuator.body)].name
                  << (mem.actuator.kind == ActuatorKind::kRotation ? " rotation" : "");
        if (mem.rate != 1) std::cout << " x" << Num(mem.rate);
        if (mem.offset != 0) std::cout << " offset " << Num(mem.offset);
      }
      std::cout << "\n";
    }
  }
  if (!m.scripts.empty()) {
    std::cout << "scripts: " << m.scripts.size() << "\n";
    for (const Script& sc : m.scripts) {
      size_t transitions = 0, actions = 0;
      for (const ScriptStateDef& st : sc.states) {
        transitions += st.transitions.size();
        actions += st.enter.size();
      }
      std::cout << "  " << sc.name << ": " << sc.states.size() << " states, starting in '"
                << sc.states[static_cast<size_t>(sc.initial)].name << "', " << transitions
                << " transitions, " << actions << " actions\n";
    }
  }
  std::cout << "joints: " << m.joints.size() << "\n";
  for (const Joint& j : m.joints) {
    const char* type = j.type == JointType::kHinge ? "hinge" : j.type == JointType::kBall ? "ball" : "fixed";
    std::cout << "  " << type << ": " << m.bodies[static_cast<size_t>(j.bodies[0])].name << " - "
              << m.bodies[static_cast<size_t>(j.bodies[1])].name
              << (j.name.empty() ? "" : " ('" + j.name + "')") << "\n";
  }
  // Parameters that predict trouble: advice on stderr, still exit 0.
  std::fflush(stdout);
  for (const Diagnostic& d : Advise(m)) std::cerr << FormatWarning(d) << "\n";
  for (const Diagnostic& d : Notes(m)) std::cerr << FormatNote(d) << "\n";
  return kExitOk;
}

// version + a hash of this binary: a cache made by another build is refused.
std::string BuildId() {
  std::string id = std::string("guidesim ") + kVersion;
  std::string exe;
  if (ReadRegularFile("/proc/self/exe", std::uint64_t{1} << 30, &exe).ok()) {
    id += " binary fnv1a64:" + HashHex(Fnv1a64(exe.data(), exe.size()));
  }
  return id;
}

namespace {
// The flesh of some deformable impacts was softened (FleshContacts::ChooseSubsteps).
void WarnSubstepsCapped(const char* command, std::int64_t timesteps) {
  if (timesteps <= 0) return;
  std::fflush(stdout);
  std::fprintf(stderr,
               "guidesim %s: warning: %lld timesteps needed more than %d substeps for a "
               "deformable impact: for those, the flesh in contact was made softer, to what %d "
               "substeps integrate stably, until the pair parts (it sinks deeper than the "
               "scene's stiffness says); a "
               "smaller timestep or a lower stiffness avoids it\n",
               command, static_cast<long long>(timesteps), FleshContacts::kMaxSubsteps,
               FleshContacts::kMaxSubsteps);
}

void PrintProfile(const char* command, const StepProfile& profile) {
  std::fflush(stdout);
  std::cout << "profile (" << command << "): wall time per phase; encode and write run on "
            << "the writer's threads, beside the others\n"
            << FormatProfile(profile);
}
}  // namespace

int RunSimulate(const SimulateArgs& args) {
  if (args.resume && args.cache.empty()) {
    std::cerr << "guidesim simulate: error: --resume needs --cache (it continues a cache)\n";
    return kExitUsage;
  }
  if (args.resume && !args.csv.empty()) {
    std::cerr << "guidesim simulate: error: --csv cannot go with --resume (the CSV would hold "
                 "only the resumed steps): write it with a run of its own\n";
    return kExitUsage;
  }
  if (args.resume && !args.contacts_csv.empty()) {
    std::cerr << "guidesim simulate: error: --contacts-csv cannot go with --resume (the CSV "
                 "would hold only the resumed steps): write it with a run of its own\n";
    return kExitUsage;
  }
  if (args.resume && !args.events_csv.empty()) {
    std::cerr << "guidesim simulate: error: --events-csv cannot go with --resume (the CSV "
                 "would hold only the resumed steps' transitions): write it with a run of its own\n";
    return kExitUsage;
  }
  if (!CheckOutputFiles("simulate",
                        {{"--csv", args.csv}, {"--contacts-csv", args.contacts_csv},
                         {"--events-csv", args.events_csv}, {"--cache", args.cache}},
                        {{"SCENE", args.scene}})) {
    return kExitUsage;
  }
  if (args.checkpoint_every_given && args.cache.empty()) {
    std::cerr << "guidesim simulate: error: --checkpoint-every needs --cache (the checkpoints "
                 "go into the cache)\n";
    return kExitUsage;
  }
  if (args.checkpoint_every_given && args.resume) {
    std::cerr << "guidesim simulate: error: --checkpoint-every cannot go with --resume (a "
                 "resumed cache keeps the interval it was begun with, so that it ends with the "
                 "bytes of an uninterrupted run)\n";
    return kExitUsage;
  }
  if (args.checkpoint_every < 0 || args.checkpoint_every > kMaxCacheFrames) {
    std::cerr << "guidesim simulate: error: --checkpoint-every: expected a whole number from 0 "
                 "to " << kMaxCacheFrames << ", got " << args.checkpoint_every << "\n";
    return kExitUsage;
  }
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
  StepProfile profile;
  SimulateShotOptions o;
  o.scene_path = args.scene;
  o.csv = args.csv;
  o.contacts_csv = args.contacts_csv;
  o.events_csv = args.events_csv;
  if (args.verbose) {
    o.on_transition = [](const std::string& line) {
      std::fprintf(stderr, "guidesim simulate: %s\n", line.c_str());
    };
  }
  o.cache = args.cache;
  o.checkpoint_every = args.checkpoint_every;
  o.resume = args.resume;
  o.build_id = BuildId();
  o.progress = !args.quiet && Progress::StderrIsTerminal();
  o.profile = args.profile ? &profile : nullptr;
  o.stop = []() { return StopSignal(); };
  const ShotResult r = SimulateShot(*model, o);
  const long long done = r.steps_done, steps = r.steps;
  std::string kept;
  if (!args.cache.empty()) {
    kept = "; '" + args.cache + "' holds the frames made so far: continue it with --resume";
  }
  std::string unwritten;  // the CSVs an interrupted run does not write
  for (const std::string* f : {&args.csv, &args.contacts_csv, &args.events_csv}) {
    if (!f->empty()) unwritten += "; '" + *f + "' not written";
  }
  switch (r.exit) {
    case ShotExit::kInterrupted:
      std::fprintf(stderr, "guidesim simulate: interrupted (%s) after %lld of %lld steps%s%s\n",
                   SignalName(r.signal), done, steps, unwritten.c_str(), kept.c_str());
      return 128 + r.signal;  // 130 for SIGINT, 143 for SIGTERM, as shells report them
    case ShotExit::kFailure:
    case ShotExit::kUsage:
      if (r.world_failed) {
        // The guard: the rows so far are of sound states, and they show the way to the blow-up.
        std::fprintf(stderr, "guidesim simulate: error: %s (after %lld of %lld steps%s%s)\n",
                     r.error.c_str(), done, steps, r.note.empty() ? "" : ("; " + r.note).c_str(),
                     kept.c_str());
      } else {
        std::cerr << "guidesim simulate: error: " << r.error << "\n";
      }
      return r.exit == ShotExit::kUsage ? kExitUsage : kExitFailure;
    case ShotExit::kOk:
      break;
  }
  // The summary line every run ends with; --stats adds its line last.
  const double wall = r.wall;
  std::printf("simulated %lld steps (%.3g s of animation) in %.2f s (%.1f steps/s)%s\n", done,
              r.time, wall, wall > 0 ? static_cast<double>(done) / wall : 0.0,
              r.resumed_from >= 0
                  ? (", resumed at frame " + std::to_string(r.resumed_from)).c_str()
                  : "");
  if (!args.cache.empty()) std::printf("wrote the simulation cache %s\n", args.cache.c_str());
  WarnSubstepsCapped("simulate", r.substeps_capped);
  if (args.profile) PrintProfile("simulate", profile);
  if (args.stats) {
    char line[256];
    std::snprintf(line, sizeof line, "stats: steps=%lld wall_s=%.6f ms_per_step=%.6f contacts_max=%d",
                  done, wall, done > 0 ? 1000.0 * wall / static_cast<double>(done) : 0.0,
                  r.contacts_max);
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
  if (!args.compare.empty() && args.compare != kCompareModes) {
    std::cerr << "guidesim render: error: --compare: expected one of: " << kCompareModes
              << "; got '" << args.compare << "'\n";
    return kExitUsage;
  }
  if (args.chunk && !args.video.empty()) {
    std::cerr << "guidesim render: error: --chunk makes no video: 'guidesim merge --video' "
                 "makes it from all the chunks' frames\n";
    return kExitUsage;
  }
  if (args.chunk && !args.compare.empty()) {
    std::cerr << "guidesim render: error: --chunk and --compare cannot be combined\n";
    return kExitUsage;
  }
  if (args.verbose && !args.compare.empty()) {
    std::cerr << "guidesim render: error: -v cannot go with --compare (its two simulations "
                 "would interleave their transitions): use simulate -v\n";
    return kExitUsage;
  }
  if (!CheckOutputFiles("render", {{"--video", args.video}},
                        {{"SCENE", args.scene}, {"--cache", args.cache}})) {
    return kExitUsage;
  }
  ProtectCacheInput(args.cache);
  RenderShotOptions o;
  o.render = RenderOptions::FromModel(m);
  if (args.width) o.render.width = *args.width;
  if (args.height) o.render.height = *args.height;
  if (args.samples) o.render.samples = *args.samples;
  if (args.overlay) {
    std::string error;
    if (!ParseOverlays(*args.overlay, &o.render.overlays, &error)) {
      std::cerr << "guidesim render: error: " << error << "\n";
      return kExitUsage;
    }
  }
  o.scene_path = args.scene;
  o.output = args.output;
  o.first = first;
  o.last = last;
  o.video = args.video;
  o.no_frames = args.no_frames;
  o.encode_threads = args.encode_threads;
  o.resume = args.resume;
  o.force = args.force;
  o.chunk = args.chunk;
  o.cache = args.cache;
  if (!args.cache.empty()) o.build_id = BuildId();
  o.progress = !args.quiet && Progress::StderrIsTerminal();
  if (args.verbose) {
    if (!m.scripts.empty() && !args.cache.empty()) {
      std::fprintf(stderr, "guidesim render: -v: the frames the cache holds come with no script "
                           "transitions (simulate -v prints them); only frames simulated past "
                           "the cache's end give theirs\n");
    }
    o.on_transition = [](const std::string& line) {
      std::fprintf(stderr, "guidesim render: %s\n", line.c_str());
    };
  }
  StepProfile profile;
  o.profile = args.profile ? &profile : nullptr;
  std::optional<StopSignals> stop_signals(std::in_place);  // Ctrl-C, SIGTERM
  o.stop = []() { return StopSignal(); };
  const ShotResult r = args.compare.empty() ? RenderShot(m, o) : RenderCompareShot(m, o);
  stop_signals.reset();
  const std::string manifest_path =
      (args.chunk ? r.dir / kChunksFolder / ChunkManifestName(first, last) : r.dir / "manifest.json")
          .string();
  switch (r.exit) {
    case ShotExit::kUsage:
    case ShotExit::kFailure:
      std::cerr << "guidesim render: error: " << r.error << "\n";
      if (!r.note.empty()) std::cerr << "guidesim render: " << r.note << "\n";
      return r.exit == ShotExit::kUsage ? kExitUsage : kExitFailure;
    case ShotExit::kInterrupted:
      if (r.listed > 0 && !args.compare.empty()) {
        // --compare has no --resume (each run measures the guided arrivals again).
        std::fprintf(stderr,
                     "guidesim render: interrupted (%s) after %d frames; %s lists them "
                     "(--compare has no --resume: rerun it to render the rest)\n",
                     SignalName(r.signal), r.written, manifest_path.c_str());
      } else if (r.listed > 0) {
        std::fprintf(stderr,
                     "guidesim render: interrupted (%s) after %d frames (%d written, %d kept by "
                     "--resume); %s is valid: rerun with --resume to go on\n",
                     SignalName(r.signal), r.written + r.kept, r.written, r.kept,
                     manifest_path.c_str());
      } else {
        std::fprintf(stderr, "guidesim render: interrupted (%s) after %d frames%s\n",
                     SignalName(r.signal), r.written + r.kept,
                     !args.no_frames ? ": no frame was written" : "; no video was written");
      }
      return 128 + r.signal;  // 130 for SIGINT, 143 for SIGTERM, as shells report them
    case ShotExit::kOk:
      break;
  }
  if (!r.note.empty()) std::cerr << "guidesim render: " << r.note << "\n";
  if (r.relooked > 0) {
    std::cerr << "guidesim render: --resume: " << CountOf(r.relooked, "frame", "frames")
              << " of the folder had been drawn with other options (overlays), drawn again "
                 "with this run's\n";
  }
  WarnSubstepsCapped("render", r.substeps_capped);
  const double fps = r.wall > 0 ? r.written / r.wall : 0.0;
  if (args.no_frames) {
    std::printf("wrote %s (%d frames) in %.2f s (%.2f fps)\n", args.video.c_str(), r.written,
                r.wall, fps);
  } else {
    std::printf("wrote %s%s (frame_%05d.png .. frame_%05d.png) to %s%s%s in %.2f s "
                "(%.2f fps)%s\n",
                CountOf(r.written, "frame", "frames").c_str(),
                r.kept ? (", kept " + std::to_string(r.kept) + " by --resume").c_str() : "",
                first, last, r.dir.string().c_str(), args.video.empty() ? "" : " and ",
                args.video.c_str(), r.wall, fps,
                args.chunk ? ("; listed in " + manifest_path).c_str() : "");
  }
  if (args.profile) PrintProfile("render", profile);
  return kExitOk;
}

}  // namespace guidesim
