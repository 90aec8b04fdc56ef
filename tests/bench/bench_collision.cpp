// FindContacts on a resting pile of 0.5 m boxes: layers of 10 x 10, centres 0.6 m apart, the
// bottom layer 1 mm into the ground plane, each layer resting face to face on the one below
// (layer k centred at y = 0.25 + 0.5 k). Margin 0.01 m per body (speculative contacts), or 0.
// Poses jitter by +-0.1 mm every call so no call repeats the previous one exactly.
//
// For comparison (the choices in lib/collision were made on these numbers): FCL's
// DynamicAABBTreeCollisionManager finding the overlapping pairs of the same pile (update +
// collide with a callback that only counts: broadphase alone), and one resting box-box pair
// through CollisionWorld against fcl::collide (ODE's boxBox2) asking for 4 contacts.
#include <benchmark/benchmark.h>
#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/narrowphase/collision.h>

#include <cmath>
#include <memory>
#include <vector>

#include "collision/collision.h"

namespace {

using namespace guidesim;

Model Pile(int n) {
  Model m;
  Body ground;
  ground.name = "ground";
  ground.is_static = true;
  ground.shape.kind = ShapeKind::kPlane;
  ground.shape.normal = Vec3(0, 1, 0);
  ground.shape.offset = 0.001;
  m.bodies.push_back(ground);
  for (int i = 0; i < n; ++i) {
    const int layer = i / 100, row = (i / 10) % 10, col = i % 10;
    Body b;
    b.name = "box" + std::to_string(i);
    b.shape.kind = ShapeKind::kBox;
    b.shape.size = Vec3(0.5, 0.5, 0.5);
    b.mass = 1.0;
    b.position = Vec3(0.6 * col, 0.25 + 0.5 * layer, 0.6 * row);
    m.bodies.push_back(b);
  }
  return m;
}

void BM_FindContactsPile(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const double margin = static_cast<double>(state.range(1)) * 1e-3;
  const Model model = Pile(n);
  CollisionWorld world(model);
  std::vector<CollisionPose> base;
  for (const Body& b : model.bodies) base.push_back({b.position, b.rotation});
  ContactQuery query;
  query.margins.assign(model.bodies.size(), margin);
  std::vector<Contact> contacts;
  std::vector<CollisionPose> poses = base;
  long calls = 0;
  size_t found = 0;
  for (auto _ : state) {
    state.PauseTiming();
    for (size_t i = 1; i < poses.size(); ++i) {
      const double t = static_cast<double>(calls + static_cast<long>(i));
      poses[i].position = base[i].position + 1e-4 * Vec3(std::sin(t), std::sin(1.3 * t), std::cos(t));
      poses[i].rotation = Quat(Eigen::AngleAxisd(1e-4 * std::sin(0.7 * t), Vec3(0, 1, 0)));
    }
    contacts.clear();
    state.ResumeTiming();
    if (Status s = world.FindContacts(poses, query, &contacts); !s.ok()) {
      state.SkipWithError(s.message().c_str());
      break;
    }
    benchmark::DoNotOptimize(contacts.data());
    found = contacts.size();
    ++calls;
  }
  state.counters["contacts"] = static_cast<double>(found);
}
BENCHMARK(BM_FindContactsPile)
    ->ArgsProduct({{100, 500, 1000, 2000}, {10, 0}})
    ->ArgNames({"boxes", "margin_mm"})
    ->Unit(benchmark::kMicrosecond);

bool CountPair(fcl::CollisionObjectd*, fcl::CollisionObjectd*, void* data) {
  ++*static_cast<long*>(data);
  return false;
}

void BM_FclBroadphasePile(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Model model = Pile(n);
  const double margin = 0.01;
  auto box = std::make_shared<fcl::Boxd>(0.5 + 2 * margin, 0.5 + 2 * margin, 0.5 + 2 * margin);
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> objects;
  std::vector<fcl::CollisionObjectd*> raw;
  for (size_t i = 1; i < model.bodies.size(); ++i) {
    objects.push_back(std::make_unique<fcl::CollisionObjectd>(box));
    fcl::Transform3d tf = fcl::Transform3d::Identity();
    tf.translation() = model.bodies[i].position;
    objects.back()->setTransform(tf);
    objects.back()->computeAABB();
    raw.push_back(objects.back().get());
  }
  fcl::DynamicAABBTreeCollisionManagerd manager;
  manager.registerObjects(raw);
  manager.setup();
  long calls = 0, pairs = 0;
  for (auto _ : state) {
    for (size_t i = 0; i < objects.size(); ++i) {
      const double t = static_cast<double>(calls + static_cast<long>(i));
      fcl::Transform3d tf = fcl::Transform3d::Identity();
      tf.translation() = model.bodies[i + 1].position +
                         1e-4 * Vec3(std::sin(t), std::sin(1.3 * t), std::cos(t));
      objects[i]->setTransform(tf);
      objects[i]->computeAABB();
    }
    manager.update();
    pairs = 0;
    manager.collide(&pairs, CountPair);
    ++calls;
  }
  state.counters["pairs"] = static_cast<double>(pairs);
}
BENCHMARK(BM_FclBroadphasePile)->Arg(1000)->Arg(2000)->ArgName("boxes")
    ->Unit(benchmark::kMicrosecond);

// One box resting on another, slightly turned: own SAT + clipping through the whole
// CollisionWorld call, against FCL's box-box alone.
void BM_BoxBoxOwn(benchmark::State& state) {
  Model m;
  Body b;
  b.shape.kind = ShapeKind::kBox;
  b.shape.size = Vec3(0.5, 0.5, 0.5);
  m.bodies = {b, b};
  CollisionWorld world(m);
  const std::vector<CollisionPose> poses = {
      {Vec3(0, 0.25, 0), Quat::Identity()},
      {Vec3(0.05, 0.749, 0.02), Quat(Eigen::AngleAxisd(0.1, Vec3(0, 1, 0)))}};
  std::vector<Contact> out;
  for (auto _ : state) {
    out.clear();
    if (Status s = world.FindContacts(poses, {}, &out); !s.ok()) {
      state.SkipWithError(s.message().c_str());
      break;
    }
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["contacts"] = static_cast<double>(out.size());
}
BENCHMARK(BM_BoxBoxOwn);

void BM_BoxBoxFcl(benchmark::State& state) {
  fcl::Boxd a(0.5, 0.5, 0.5), b(0.5, 0.5, 0.5);
  fcl::Transform3d ta = fcl::Transform3d::Identity(), tb = fcl::Transform3d::Identity();
  ta.translation() = Vec3(0, 0.25, 0);
  tb.linear() = Eigen::AngleAxisd(0.1, Vec3(0, 1, 0)).toRotationMatrix();
  tb.translation() = Vec3(0.05, 0.749, 0.02);
  fcl::CollisionRequestd req(4, true);
  size_t found = 0;
  for (auto _ : state) {
    fcl::CollisionResultd res;
    fcl::collide(&a, ta, &b, tb, req, res);
    found = res.numContacts();
    benchmark::DoNotOptimize(found);
  }
  state.counters["contacts"] = static_cast<double>(found);
}
BENCHMARK(BM_BoxBoxFcl);

}  // namespace

BENCHMARK_MAIN();
