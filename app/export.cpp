// guidesim export SCENE -o shot.glb|shot.gltf: the shot as a glTF 2.0 file (lib/gltf,
// docs/export.md), its frames from a simulation cache (--cache) or by simulating.
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <string>

#include "app/commands.h"
#include "app/common.h"
#include "core/atomic_file.h"
#include "core/progress.h"
#include "gltf/gltf.h"
#include "guidesim/version.h"
#include "scene/loader.h"
#include "shot/frame_source.h"

namespace guidesim {
namespace {

bool EndsWith(const std::string& s, const std::string& tail) {
  return s.size() > tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

}  // namespace

int RunExport(const ExportArgs& args) {
  const bool binary = EndsWith(args.output, ".glb");
  if (!binary && !EndsWith(args.output, ".gltf")) {
    std::cerr << "guidesim export: error: -o: expected a .glb or .gltf file, got '"
              << args.output << "'\n";
    return kExitUsage;
  }
  const std::optional<Model> loaded = LoadOrReport(args.scene, args.assets);
  if (!loaded) return kExitUsage;
  const Model& m = *loaded;
  int first = 0, last = m.FrameCount() - 1;
  if (!args.frames.empty()) {
    std::string error;
    if (!ParseFrameRange(args.frames, m.FrameCount(), &first, &last, &error)) {
      std::cerr << "guidesim export: error: " << error << "\n";
      return kExitUsage;
    }
  }
  if (!CheckOutputFiles("export", {{"-o", args.output}},
                        {{"SCENE", args.scene}, {"--cache", args.cache}})) {
    return kExitUsage;
  }
  ProtectCacheInput(args.cache);
  const auto start = std::chrono::steady_clock::now();
  GltfExporter exporter;
  GltfOptions options;
  options.binary = binary;
  options.generator = std::string("guidesim ") + kVersion;
  if (Status s = exporter.Begin(m, options); !s.ok()) {
    std::cerr << "guidesim export: error: " << s.message() << "\n";
    return kExitFailure;
  }
  // The output's folder must be writable before the shot is simulated.
  AtomicFile file(args.output);
  if (Status s = file.Open(); !s.ok()) {
    std::cerr << "guidesim export: error: " << s.message() << "\n";
    return kExitFailure;
  }
  const ShotFramesOptions o = ShotFrames(args.scene, args.cache);
  std::optional<StopSignals> stop_signals(std::in_place);
  Progress progress(last + 1, "frames", !args.quiet && Progress::StderrIsTerminal());
  Status frame_status;
  ShotFramesResult result;
  const Status run = ForEachShotFrame(
      m, o, last,
      [&](const FrameSnapshot& frame) {
        frame_status = frame.frame < first ? exporter.SkipFrame(frame) : exporter.AddFrame(frame);
        progress.Update(static_cast<long>(frame.frame + 1));
        return frame_status.ok();
      },
      &result);
  progress.Finish();
  stop_signals.reset();
  if (!result.note.empty()) std::cerr << "guidesim export: " << result.note << "\n";
  if (!run.ok() || !frame_status.ok()) {
    std::cerr << "guidesim export: error: " << (run.ok() ? frame_status : run).message()
              << "; '" << args.output << "' not written\n";
    return kExitFailure;
  }
  if (result.signal != 0) {
    std::fprintf(stderr, "guidesim export: interrupted (%s); '%s' not written\n",
                 SignalName(result.signal), args.output.c_str());
    return 128 + result.signal;
  }
  std::string bytes;
  GltfStats stats;
  if (Status s = exporter.Finish(&bytes, &stats); !s.ok()) {
    std::cerr << "guidesim export: error: " << s.message() << "\n";
    return kExitFailure;
  }
  const bool written = std::fwrite(bytes.data(), 1, bytes.size(), file.file()) == bytes.size();
  const Status committed = written ? file.Commit()
                                   : Status::Error("cannot write '" + args.output + "'");
  if (!committed.ok()) {
    std::cerr << "guidesim export: error: " << committed.message() << "\n";
    return kExitFailure;
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("export: %lld frames, %d bodies, %zu bytes -> %s (%.2f s)\n",
              static_cast<long long>(stats.frames), stats.bodies, bytes.size(),
              args.output.c_str(), wall);
  return kExitOk;
}

}  // namespace guidesim
