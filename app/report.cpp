// guidesim report SCENE [-o DIR] [--cache FILE]: the shot report (lib/report, docs/report.md),
// DIR/report.html and DIR/report.md, from a simulation cache (--cache) or by simulating.
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <system_error>

#include "app/commands.h"
#include "app/common.h"
#include "core/atomic_file.h"
#include "core/progress.h"
#include "report/report.h"
#include "scene/loader.h"
#include "shot/frame_source.h"
#include "shot/shot.h"
#include "shot/shot_folder.h"

namespace guidesim {

namespace fs = std::filesystem;

int RunReport(const ReportArgs& args) {
  const std::optional<Model> loaded = LoadOrReport(args.scene, args.assets);
  if (!loaded) return kExitUsage;
  const Model& m = *loaded;
  fs::path dir(args.output);
  if (args.output.empty()) {
    if (Status s = DefaultOutputFolder(m.name, &dir); !s.ok()) {
      std::cerr << "guidesim report: error: " << s.message() << "\n";
      return kExitUsage;
    }
    dir /= "report";
  }
  ProtectCacheInput(args.cache);
  const auto start = std::chrono::steady_clock::now();
  // The folder must be there, writable and ours (locked) before the shot is simulated; it is
  // removed again if this run made it and writes nothing.
  ShotFolder folder;
  if (Status s = folder.Open(dir); !s.ok()) {
    std::cerr << "guidesim report: error: " << s.message() << "\n";
    return kExitFailure;
  }
  ReportBuilder builder(m);
  ShotFramesOptions o = ShotFrames(args.scene, args.cache);
  o.meshes = false;  // the report draws no surface
  std::optional<StopSignals> stop_signals(std::in_place);
  Progress progress(m.FrameCount(), "frames", !args.quiet && Progress::StderrIsTerminal());
  ShotFramesResult result;
  const Status run = ForEachShotFrame(
      m, o, -1,
      [&](const FrameSnapshot& frame) {
        builder.AddFrame(frame);
        progress.Update(static_cast<long>(frame.frame + 1));
        return true;
      },
      &result);
  progress.Finish();
  stop_signals.reset();
  if (!result.note.empty()) std::cerr << "guidesim report: " << result.note << "\n";
  if (!run.ok()) {
    std::cerr << "guidesim report: error: " << run.message() << "; no report written\n";
    folder.RemoveIfMade();
    return kExitFailure;
  }
  if (result.signal != 0) {
    std::fprintf(stderr, "guidesim report: interrupted (%s); no report written\n",
                 SignalName(result.signal));
    folder.RemoveIfMade();
    return 128 + result.signal;
  }
  // The files are opened only now (the folder was checked writable): a run that fails before
  // leaves no temporary file, so the folder it made can go.
  const std::string html_path = (dir / "report.html").string();
  const std::string md_path = (dir / "report.md").string();
  AtomicFile html_file(html_path), md_file(md_path);
  for (AtomicFile* f : {&html_file, &md_file}) {
    if (Status s = f->Open(); !s.ok()) {
      std::cerr << "guidesim report: error: " << s.message() << "\n";
      return kExitFailure;
    }
  }
  const ShotReport report = builder.Build();
  const std::string html = ReportHtml(report);
  const std::string md = ReportMarkdown(report);
  for (auto [f, bytes] : {std::pair<AtomicFile*, const std::string*>{&html_file, &html},
                          std::pair<AtomicFile*, const std::string*>{&md_file, &md}}) {
    const bool written = std::fwrite(bytes->data(), 1, bytes->size(), f->file()) == bytes->size();
    const Status committed =
        written ? f->Commit() : Status::Error("cannot write '" + f->path() + "'");
    if (!committed.ok()) {
      std::cerr << "guidesim report: error: " << committed.message() << "\n";
      return kExitFailure;
    }
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("report: %s, %s (%s, %s, %.2f s)\n", html_path.c_str(), md_path.c_str(),
              CountOf(static_cast<long long>(report.bodies.size()), "guided body", "guided bodies")
                  .c_str(),
              CountOf(static_cast<long long>(report.flags.size()), "red flag", "red flags").c_str(),
              wall);
  return kExitOk;
}

}  // namespace guidesim
