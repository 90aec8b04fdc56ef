#include "app/common.h"

#include <atomic>
#include <cstdlib>
#include <iostream>
#include <utility>

#include "app/commands.h"
#include "scene/loader.h"

namespace guidesim {
namespace {

std::atomic<int> g_signal{0};
extern "C" void OnStopSignal(int sig) { g_signal = sig; }

}  // namespace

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
  ProtectSceneInputs(*r.model);
  return std::move(r.model);
}

void ProtectSceneInputs(const Model& model) {
  ProtectInputFile(model.file, "the scene file");
  auto protect = [](const Shape& shape, auto& self) -> void {
    if (shape.kind == ShapeKind::kMesh) ProtectInputFile(shape.mesh.file, "a mesh file");
    for (const ShapeChild& c : shape.children) self(c.shape, self);
  };
  for (const Body& b : model.bodies) {
    protect(b.shape, protect);
    if (b.visual) ProtectInputFile(b.visual->mesh.file, "a mesh file");
  }
}

void ProtectCacheInput(const std::string& cache) {
  ProtectInputFile(cache, "the simulation cache");
}

bool CheckOutputFiles(const char* command, const std::vector<NamedPath>& outputs,
                      const std::vector<NamedPath>& inputs) {
  const Status s = CheckDistinctFiles(outputs, inputs);
  if (!s.ok()) std::cerr << "guidesim " << command << ": error: " << s.message() << "\n";
  return s.ok();
}

StopSignals::StopSignals() {
  g_signal = 0;
  struct sigaction action {};
  action.sa_handler = OnStopSignal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, &int_);
  sigaction(SIGTERM, &action, &term_);
}

StopSignals::~StopSignals() {
  sigaction(SIGINT, &int_, nullptr);
  sigaction(SIGTERM, &term_, nullptr);
}

int StopSignal() { return g_signal.load(); }

const char* SignalName(int sig) { return sig == SIGTERM ? "SIGTERM" : "SIGINT"; }

ShotFramesOptions ShotFrames(const std::string& scene, const std::string& cache) {
  ShotFramesOptions o;
  o.scene_path = scene;
  o.cache = cache;
  if (!cache.empty()) o.build_id = BuildId();
  o.stop = []() { return StopSignal(); };
  return o;
}

std::string CountOf(long long n, const char* singular, const char* plural) {
  return std::to_string(n) + " " + (n == 1 ? singular : plural);
}

}  // namespace guidesim
