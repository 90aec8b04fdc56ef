// The glTF mapping (lib/gltf, docs/export.md), read back with tinygltf's loader: nodes,
// names, keys, times, poses, materials, camera, lights, visibility, morph targets; the
// exporter's errors; the CLI's usage errors.
#include <gtest/gtest.h>

#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "app/run_guidesim.h"
#include "deform/contact.h"
#include "deform/display.h"
#include "gltf/gltf.h"
#include "scene_text.h"
#include "sim/frames.h"
#include "sim/world.h"
#include "temp_dir.h"

namespace guidesim {
namespace {

// A falling ball, a floor, a box that spawns at 0.5 s, a camera following the ball, an
// ambient, a directional and a point light; 1 s at 10 fps (11 frames), dt 0.05 s.
const char* kScene = R"(guidesim: 1
name: mapping
duration: 1.0
fps: 10
timestep: 0.05
camera: {position: [0, 2, 6], follow: ball, fov: 50}
render: {width: 640, height: 480}
lights:
  - {type: ambient, color: "#ffffff", intensity: 0.25}
  - {type: directional, direction: [0, -1, 0], color: "#ff8000", intensity: 2}
  - {type: point, position: [1, 4, 2], intensity: 10}
materials:
  red: {color: "#bf4020", shininess: 32}
  floor: {color: "#808080", shininess: 8, checker: {color: "#404040", size: 0.5}}
bodies:
  - name: floor
    type: static
    shape: {plane: {}}
    material: floor
  - name: ball
    shape: {sphere: {radius: 0.25}}
    position: [0, 2, 0]
    material: red
  - name: crate
    shape: {box: {size: [0.4, 0.4, 0.4]}}
    position: [1, 1, 0]
    spawn_time: 0.5
)";

std::vector<FrameSnapshot> Simulate(const Model& model) {
  std::vector<FrameSnapshot> frames;
  World world(model);
  const bool ok = RunFrames(world, 0, model.FrameCount() - 1, [&](const FrameSnapshot& f) {
    frames.push_back(f);
    return true;
  });
  EXPECT_TRUE(ok);
  return frames;
}

// Exports `frames` (all added) and loads the .glb back.
tinygltf::Model ExportAndLoad(const Model& model, const std::vector<FrameSnapshot>& frames,
                              GltfStats* stats = nullptr, bool binary = true) {
  GltfExporter exporter;
  GltfOptions options;
  options.binary = binary;
  Status s = exporter.Begin(model, options);
  EXPECT_TRUE(s.ok()) << s.message();
  for (const FrameSnapshot& f : frames) {
    s = exporter.AddFrame(f);
    EXPECT_TRUE(s.ok()) << s.message();
  }
  std::string bytes;
  GltfStats local;
  s = exporter.Finish(&bytes, stats ? stats : &local);
  EXPECT_TRUE(s.ok()) << s.message();
  tinygltf::Model out;
  tinygltf::TinyGLTF loader;
  std::string error, warning;
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
  const bool loaded =
      binary ? loader.LoadBinaryFromMemory(&out, &error, &warning, data,
                                           static_cast<unsigned int>(bytes.size()))
             : loader.LoadASCIIFromString(&out, &error, &warning, bytes.data(),
                                          static_cast<unsigned int>(bytes.size()), "");
  EXPECT_TRUE(loaded) << error;
  return out;
}

// The floats of a (dense) accessor.
std::vector<float> Floats(const tinygltf::Model& g, int accessor) {
  const tinygltf::Accessor& a = g.accessors[static_cast<size_t>(accessor)];
  const tinygltf::BufferView& v = g.bufferViews[static_cast<size_t>(a.bufferView)];
  const int components = tinygltf::GetNumComponentsInType(static_cast<uint32_t>(a.type));
  std::vector<float> out(a.count * static_cast<size_t>(components));
  std::memcpy(out.data(), g.buffers[0].data.data() + v.byteOffset + a.byteOffset,
              out.size() * sizeof(float));
  return out;
}

int NodeIndex(const tinygltf::Model& g, const std::string& name) {
  for (size_t i = 0; i < g.nodes.size(); ++i) {
    if (g.nodes[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

// The sampler of the channel animating `path` of node `node`, or null.
const tinygltf::AnimationSampler* SamplerOf(const tinygltf::Model& g, int node,
                                            const std::string& path) {
  const tinygltf::Animation& a = g.animations.at(0);
  for (const auto& c : a.channels) {
    if (c.target_node == node && c.target_path == path) {
      return &a.samplers[static_cast<size_t>(c.sampler)];
    }
  }
  return nullptr;
}

TEST(gltf_mapping, NodesNamesKeysAndTimes) {
  const Model model = test::LoadModel(kScene);
  const std::vector<FrameSnapshot> frames = Simulate(model);
  ASSERT_EQ(frames.size(), 11u);
  GltfStats stats;
  const tinygltf::Model g = ExportAndLoad(model, frames, &stats);
  EXPECT_EQ(stats.frames, 11);
  EXPECT_EQ(stats.bodies, 3);
  // 3 bodies, the camera, 2 lights (the ambient one has no node).
  ASSERT_EQ(g.nodes.size(), 6u);
  EXPECT_EQ(g.nodes[0].name, "floor");
  EXPECT_EQ(g.nodes[1].name, "ball");
  EXPECT_EQ(g.nodes[2].name, "crate");
  EXPECT_EQ(g.nodes[3].name, "guidesim.camera");
  EXPECT_EQ(g.nodes[4].name, "guidesim.light_1");
  EXPECT_EQ(g.nodes[5].name, "guidesim.light_2");
  ASSERT_EQ(g.scenes.size(), 1u);
  EXPECT_EQ(g.scenes[0].nodes.size(), 6u);  // flat: every node a root
  for (const tinygltf::Node& n : g.nodes) EXPECT_TRUE(n.children.empty()) << n.name;
  ASSERT_EQ(g.animations.size(), 1u);
  for (int b = 0; b < 3; ++b) {
    for (const char* path : {"translation", "rotation"}) {
      const tinygltf::AnimationSampler* s = SamplerOf(g, b, path);
      ASSERT_NE(s, nullptr) << b << " " << path;
      EXPECT_EQ(s->interpolation, "LINEAR");
      const std::vector<float> times = Floats(g, s->input);
      ASSERT_EQ(times.size(), 11u);
      for (size_t f = 0; f < times.size(); ++f) {
        EXPECT_EQ(times[f], static_cast<float>(static_cast<double>(f) / 10.0)) << f;
      }
      EXPECT_EQ(g.accessors[static_cast<size_t>(s->output)].count, 11u);
    }
  }
  // The extras a client checks the frames with.
  const tinygltf::Value& extras = g.asset.extras.Get("guidesim");
  ASSERT_TRUE(extras.IsObject());
  EXPECT_EQ(extras.Get("fps").GetNumberAsDouble(), 10.0);
  EXPECT_EQ(extras.Get("frame_count").GetNumberAsInt(), 11);
  EXPECT_EQ(extras.Get("first_frame").GetNumberAsInt(), 0);
  EXPECT_NEAR(extras.Get("ambient_linear").Get(0).GetNumberAsDouble(), 0.25, 1e-12);
}

TEST(gltf_mapping, TranslationAndRotationKeysAreTheSnapshotPoses) {
  const Model model = test::LoadModel(kScene);
  const std::vector<FrameSnapshot> frames = Simulate(model);
  const tinygltf::Model g = ExportAndLoad(model, frames);
  const int ball = NodeIndex(g, "ball");
  const std::vector<float> t = Floats(g, SamplerOf(g, ball, "translation")->output);
  const std::vector<float> r = Floats(g, SamplerOf(g, ball, "rotation")->output);
  for (size_t f = 0; f < frames.size(); ++f) {
    const BodyPose& pose = frames[f].poses[1];
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(t[3 * f + static_cast<size_t>(k)], static_cast<float>(pose.position[k]));
    }
    const Quat q = pose.rotation.normalized();
    const double dot = std::abs(q.x() * r[4 * f] + q.y() * r[4 * f + 1] + q.z() * r[4 * f + 2] +
                                q.w() * r[4 * f + 3]);
    EXPECT_NEAR(dot, 1.0, 1e-6) << f;
  }
  // The ball falls: the last key is lower than the first.
  EXPECT_LT(t[3 * 10 + 1], t[1] - 1.0f);
  // The node's own transform is frame 0's pose.
  EXPECT_EQ(g.nodes[static_cast<size_t>(ball)].translation[1], static_cast<double>(t[1]));
}

TEST(gltf_mapping, UnspawnedBodyHasScaleZeroWithStep) {
  const Model model = test::LoadModel(kScene);
  const std::vector<FrameSnapshot> frames = Simulate(model);
  const tinygltf::Model g = ExportAndLoad(model, frames);
  const int crate = NodeIndex(g, "crate");
  const tinygltf::AnimationSampler* s = SamplerOf(g, crate, "scale");
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(s->interpolation, "STEP");
  const std::vector<float> scale = Floats(g, s->output);
  ASSERT_EQ(scale.size(), 33u);
  for (size_t f = 0; f < 11; ++f) {
    const float expected = frames[f].poses[2].visible ? 1.0f : 0.0f;
    EXPECT_EQ(scale[3 * f], expected) << f;
  }
  EXPECT_EQ(scale[0], 0.0f);       // t = 0: not spawned
  EXPECT_EQ(scale[3 * 10], 1.0f);  // t = 1 s: spawned at 0.5 s
  EXPECT_EQ(g.nodes[static_cast<size_t>(crate)].scale, (std::vector<double>{0, 0, 0}));
  // Bodies that are always shown get no scale channel.
  EXPECT_EQ(SamplerOf(g, NodeIndex(g, "ball"), "scale"), nullptr);
}

TEST(gltf_mapping, MaterialsAreLinearPbr) {
  EXPECT_DOUBLE_EQ(GltfSrgbToLinear(0.0), 0.0);
  EXPECT_DOUBLE_EQ(GltfSrgbToLinear(1.0), 1.0);
  EXPECT_NEAR(GltfSrgbToLinear(0.5), 0.214041, 1e-6);
  EXPECT_NEAR(GltfSrgbToLinear(0.04), 0.04 / 12.92, 1e-15);  // the linear segment
  EXPECT_NEAR(GltfRoughnessFromShininess(32), std::pow(2.0 / 34.0, 0.25), 1e-15);
  EXPECT_NEAR(GltfRoughnessFromShininess(0), 1.0, 1e-15);

  const Model model = test::LoadModel(kScene);
  const tinygltf::Model g = ExportAndLoad(model, Simulate(model));
  // floor, red (first used by these bodies), then the default for the crate.
  ASSERT_EQ(g.materials.size(), 3u);
  EXPECT_EQ(g.materials[0].name, "floor");
  EXPECT_EQ(g.materials[1].name, "red");
  EXPECT_EQ(g.materials[2].name, "default");
  const auto& red = g.materials[1].pbrMetallicRoughness;
  EXPECT_NEAR(red.baseColorFactor[0], GltfSrgbToLinear(0xbf / 255.0), 1e-12);
  EXPECT_NEAR(red.baseColorFactor[1], GltfSrgbToLinear(0x40 / 255.0), 1e-12);
  EXPECT_NEAR(red.baseColorFactor[2], GltfSrgbToLinear(0x20 / 255.0), 1e-12);
  EXPECT_EQ(red.baseColorFactor[3], 1.0);
  EXPECT_EQ(red.metallicFactor, 0.0);
  EXPECT_NEAR(red.roughnessFactor, std::pow(2.0 / 34.0, 0.25), 1e-12);
  // The checker: the base colour, and the second colour in the material's extras.
  EXPECT_TRUE(g.materials[0].extras.Get("guidesim").Has("checker_color_linear"));
  EXPECT_EQ(g.meshes[static_cast<size_t>(g.nodes[1].mesh)].primitives[0].material, 1);
}

TEST(gltf_mapping, CameraLooksAtItsTarget) {
  // Closed forms: from +Z at the origin, no turn; from +X, a quarter turn about +Y.
  const Quat front = GltfLookRotation(Vec3(0, 0, 5), Vec3::Zero(), Vec3::UnitY());
  EXPECT_NEAR(std::abs(front.w()), 1.0, 1e-12);
  const Quat side = GltfLookRotation(Vec3(5, 0, 0), Vec3::Zero(), Vec3::UnitY());
  const Quat quarter(Eigen::AngleAxisd(kPi / 2, Vec3::UnitY()));
  EXPECT_NEAR(std::abs(side.dot(quarter)), 1.0, 1e-12);
  // Any view: -Z towards the target, +Y in the plane of the up hint.
  const Vec3 eye(1, 2, 3), target(-2, 0.5, 1), up(0, 1, 0);
  const Quat q = GltfLookRotation(eye, target, up);
  EXPECT_NEAR((q * Vec3(0, 0, -1) - (target - eye).normalized()).norm(), 0, 1e-12);
  EXPECT_NEAR((q * Vec3(1, 0, 0)).dot(up), 0, 1e-12);  // no roll
  EXPECT_GT((q * Vec3(0, 1, 0)).dot(up), 0);

  // The exported camera follows the ball: its key at each frame looks at the ball.
  const Model model = test::LoadModel(kScene);
  const std::vector<FrameSnapshot> frames = Simulate(model);
  const tinygltf::Model g = ExportAndLoad(model, frames);
  const int camera = NodeIndex(g, "guidesim.camera");
  ASSERT_EQ(g.nodes[static_cast<size_t>(camera)].camera, 0);
  const tinygltf::Camera& c = g.cameras[0];
  EXPECT_EQ(c.type, "perspective");
  EXPECT_NEAR(c.perspective.yfov, DegToRad(50), 1e-12);
  EXPECT_NEAR(c.perspective.aspectRatio, 640.0 / 480.0, 1e-12);
  const std::vector<float> eyes = Floats(g, SamplerOf(g, camera, "translation")->output);
  const std::vector<float> rots = Floats(g, SamplerOf(g, camera, "rotation")->output);
  ASSERT_EQ(rots.size(), 44u);
  for (size_t f = 0; f < 11; ++f) {
    const Quat r(rots[4 * f + 3], rots[4 * f], rots[4 * f + 1], rots[4 * f + 2]);
    const Vec3 e(eyes[3 * f], eyes[3 * f + 1], eyes[3 * f + 2]);
    const Vec3 to_ball = (frames[f].poses[1].position - e).normalized();
    EXPECT_NEAR((r.normalized() * Vec3(0, 0, -1) - to_ball).norm(), 0, 1e-6) << f;
    EXPECT_EQ(e, Vec3(0, 2, 6).cast<float>().cast<double>());  // follow: NAME only aims
  }
}

TEST(gltf_mapping, LightsArePunctual) {
  EXPECT_NEAR(GltfLightIntensity(2), 2 * kPi, 1e-12);
  const Model model = test::LoadModel(kScene);
  const tinygltf::Model g = ExportAndLoad(model, Simulate(model));
  ASSERT_EQ(g.lights.size(), 2u);
  EXPECT_EQ(g.lights[0].type, "directional");
  EXPECT_NEAR(g.lights[0].intensity, 2 * kPi, 1e-12);
  EXPECT_NEAR(g.lights[0].color[0], 1.0, 1e-12);
  EXPECT_NEAR(g.lights[0].color[1], GltfSrgbToLinear(0x80 / 255.0), 1e-12);
  EXPECT_EQ(g.lights[1].type, "point");
  EXPECT_NEAR(g.lights[1].intensity, 10 * kPi, 1e-12);
  const tinygltf::Node& sun = g.nodes[static_cast<size_t>(NodeIndex(g, "guidesim.light_1"))];
  ASSERT_TRUE(sun.extensions.count("KHR_lights_punctual"));
  EXPECT_EQ(sun.extensions.at("KHR_lights_punctual").Get("light").GetNumberAsInt(), 0);
  const Quat q(sun.rotation[3], sun.rotation[0], sun.rotation[1], sun.rotation[2]);
  EXPECT_NEAR((q * Vec3(0, 0, -1) - Vec3(0, -1, 0)).norm(), 0, 1e-12);  // shines down
  const tinygltf::Node& lamp = g.nodes[static_cast<size_t>(NodeIndex(g, "guidesim.light_2"))];
  EXPECT_EQ(lamp.translation, (std::vector<double>{1, 4, 2}));
  EXPECT_NE(std::find(g.extensionsUsed.begin(), g.extensionsUsed.end(), "KHR_lights_punctual"),
            g.extensionsUsed.end());
}

TEST(gltf_mapping, GltfTextHasTheSameContent) {
  const Model model = test::LoadModel(kScene);
  const tinygltf::Model g = ExportAndLoad(model, Simulate(model), nullptr, /*binary=*/false);
  EXPECT_EQ(g.nodes.size(), 6u);
  ASSERT_EQ(g.buffers.size(), 1u);
  EXPECT_GT(g.buffers[0].data.size(), 1000u);  // decoded from the data URI
  // One self-contained file: the buffer is a data URI, no side .bin.
  GltfExporter exporter;
  GltfOptions options;
  options.binary = false;
  ASSERT_TRUE(exporter.Begin(model, options).ok());
  for (const FrameSnapshot& f : Simulate(model)) ASSERT_TRUE(exporter.AddFrame(f).ok());
  std::string text;
  ASSERT_TRUE(exporter.Finish(&text, nullptr).ok());
  EXPECT_NE(text.find("\"uri\": \"data:application/octet-stream;base64,"), std::string::npos);
  EXPECT_EQ(text.find(".bin\""), std::string::npos);
}

// A deformable ball dropped on a floor: its landing frames become morph targets.
const char* kSoftScene = R"(guidesim: 1
name: soft
duration: 0.8
fps: 30
bodies:
  - name: floor
    type: static
    shape: {plane: {}}
  - name: blob
    shape: {sphere: {radius: 0.3}}
    deformable: {thickness: 0.15, stiffness: 3.0e4, damping: 0.3}
    mass: 2
    position: [0, 0.6, 0]
)";

TEST(gltf_morph, DeformedFramesAreMorphTargetsShownOneAtATime) {
  const Model model = test::LoadModel(kSoftScene);
  const std::vector<FrameSnapshot> frames = Simulate(model);
  int deformed = 0;
  for (const FrameSnapshot& f : frames) deformed += f.meshes.empty() ? 0 : 1;
  ASSERT_GT(deformed, 3);
  GltfStats stats;
  const tinygltf::Model g = ExportAndLoad(model, frames, &stats);
  const int blob = NodeIndex(g, "blob");
  const tinygltf::Mesh& mesh = g.meshes[static_cast<size_t>(g.nodes[static_cast<size_t>(blob)].mesh)];
  const size_t targets = mesh.primitives[0].targets.size();
  EXPECT_EQ(static_cast<int>(targets), stats.morph_targets);
  EXPECT_GT(targets, 0u);
  EXPECT_LE(static_cast<int>(targets), deformed);
  EXPECT_EQ(mesh.weights.size(), targets);
  // The rest mesh: one glTF vertex per display-mesh vertex.
  const deform::DisplayMesh display = deform::MakeDisplayMesh(
      deform::FleshOf(model.bodies[1].shape, *model.bodies[1].deformable),
      deform::kSceneDisplayDetail);
  const tinygltf::Accessor& position =
      g.accessors[static_cast<size_t>(mesh.primitives[0].attributes.at("POSITION"))];
  EXPECT_EQ(position.count, display.rest.vertices.size());
  for (const auto& target : mesh.primitives[0].targets) {
    const tinygltf::Accessor& a = g.accessors[static_cast<size_t>(target.at("POSITION"))];
    EXPECT_TRUE(a.sparse.isSparse);
    EXPECT_EQ(a.count, display.rest.vertices.size());
    EXPECT_TRUE(target.count("NORMAL"));
  }
  // Weights: STEP, frames x targets values, exactly one 1 at each deformed frame.
  const tinygltf::AnimationSampler* s = SamplerOf(g, blob, "weights");
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(s->interpolation, "STEP");
  const tinygltf::Accessor& w = g.accessors[static_cast<size_t>(s->output)];
  EXPECT_EQ(w.count, frames.size() * targets);
  ASSERT_TRUE(w.sparse.isSparse);
  EXPECT_LE(w.sparse.count, deformed);
  // Each sparse index is frame * targets + target, of a frame with a deformed surface.
  const tinygltf::BufferView& iv = g.bufferViews[static_cast<size_t>(w.sparse.indices.bufferView)];
  std::vector<std::uint32_t> where(static_cast<size_t>(w.sparse.count));
  std::memcpy(where.data(), g.buffers[0].data.data() + iv.byteOffset, where.size() * 4);
  for (std::uint32_t i : where) {
    const size_t frame = i / targets;
    ASSERT_LT(frame, frames.size());
    EXPECT_FALSE(frames[frame].meshes.empty()) << frame;
  }
}

TEST(gltf_morph, RefusesAPerFrameMeshOfAnotherVertexCount) {
  const Model model = test::LoadModel(kSoftScene);
  GltfExporter exporter;
  ASSERT_TRUE(exporter.Begin(model, GltfOptions{}).ok());
  FrameSnapshot frame;
  frame.frame = 0;
  frame.poses.resize(2);
  BodyMesh m;
  m.body = 1;
  m.mesh = deform::MakeDisplayMesh(
               deform::FleshOf(model.bodies[1].shape, *model.bodies[1].deformable),
               deform::kSceneDisplayDetail)
               .rest;
  const size_t rest = m.mesh.vertices.size();
  m.mesh.vertices.pop_back();
  frame.meshes.push_back(m);
  const Status s = exporter.AddFrame(frame);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message(), "frame 0: body 'blob': per-frame mesh has " + std::to_string(rest - 1) +
                             " vertices, the rest mesh " + std::to_string(rest) +
                             " (a morph target moves the rest mesh's vertices)");
  // A rigid body's per-frame mesh is refused too.
  FrameSnapshot rigid = frame;
  rigid.meshes[0].body = 0;
  EXPECT_EQ(exporter.AddFrame(rigid).message(),
            "frame 0: body 'floor' has a per-frame mesh, but the export keeps per-frame "
            "surfaces only for deformable bodies drawn with their rest mesh");
}

TEST(gltf_morph, RefusesMoreMorphTargetsThanTheLimit) {
  // A long shot whose every frame shows another surface (vertex 0 pushed out a little more
  // each frame): the 10001st distinct surface is refused, at its frame.
  const std::string scene = std::string(kSoftScene).replace(
      std::string(kSoftScene).find("duration: 0.8"), 13, "duration: 400");
  const Model model = test::LoadModel(scene);
  ASSERT_GT(model.FrameCount(), kMaxGltfMorphTargets + 1);
  GltfExporter exporter;
  ASSERT_TRUE(exporter.Begin(model, GltfOptions{}).ok());
  FrameSnapshot frame;
  frame.poses.resize(2);
  BodyMesh m;
  m.body = 1;
  m.mesh = deform::MakeDisplayMesh(
               deform::FleshOf(model.bodies[1].shape, *model.bodies[1].deformable),
               deform::kSceneDisplayDetail)
               .rest;
  const Vec3 rest = m.mesh.vertices[0];
  frame.meshes.push_back(m);
  Status s;
  std::int64_t f = 0;
  for (; f <= kMaxGltfMorphTargets && s.ok(); ++f) {
    frame.frame = f;
    frame.meshes[0].mesh.vertices[0] = rest * (1.0 + 1e-4 * static_cast<double>(f + 1));
    s = exporter.AddFrame(frame);
  }
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(f - 1, kMaxGltfMorphTargets);
  EXPECT_EQ(s.message(), "frame 10000: body 'blob': more than 10000 frames with a deformed "
                         "surface: the export's limit of morph targets per body "
                         "(kMaxGltfMorphTargets) is reached");
}

TEST(gltf_morph, RepeatedSurfacesShareOneTarget) {
  const Model model = test::LoadModel(kSoftScene);
  GltfExporter exporter;
  ASSERT_TRUE(exporter.Begin(model, GltfOptions{}).ok());
  FrameSnapshot frame;
  frame.poses.resize(2);
  BodyMesh m;
  m.body = 1;
  m.mesh = deform::MakeDisplayMesh(
               deform::FleshOf(model.bodies[1].shape, *model.bodies[1].deformable),
               deform::kSceneDisplayDetail)
               .rest;
  m.mesh.vertices[5] *= 0.9;  // one dent, shown at frames 0, 1, 3; frame 2 the rest surface
  for (std::int64_t f = 0; f < 4; ++f) {
    frame.frame = f;
    frame.meshes.clear();
    if (f != 2) frame.meshes.push_back(m);
    ASSERT_TRUE(exporter.AddFrame(frame).ok());
  }
  std::string bytes;
  GltfStats stats;
  ASSERT_TRUE(exporter.Finish(&bytes, &stats).ok());
  EXPECT_EQ(stats.morph_targets, 1);
}

TEST(gltf_errors, FramesOutOfOrderAndNoFrames) {
  const Model model = test::LoadModel(kScene);
  GltfExporter exporter;
  ASSERT_TRUE(exporter.Begin(model, GltfOptions{}).ok());
  std::string bytes;
  EXPECT_EQ(exporter.Finish(&bytes, nullptr).message(), "the glTF export has no frame");
  FrameSnapshot frame;
  frame.frame = 1;
  frame.poses.resize(3);
  EXPECT_EQ(exporter.AddFrame(frame).message(),
            "the glTF export got frame 1 where frame 0 was due: frames must come in order "
            "from frame 0");
  frame.frame = 0;
  frame.poses.resize(2);
  EXPECT_EQ(exporter.AddFrame(frame).message(), "frame 0: 2 poses for 3 bodies");
}

TEST(gltf_errors, SkippedFramesKeepTheirTimes) {
  const Model model = test::LoadModel(kScene);
  const std::vector<FrameSnapshot> frames = Simulate(model);
  GltfExporter exporter;
  ASSERT_TRUE(exporter.Begin(model, GltfOptions{}).ok());
  for (size_t f = 0; f < frames.size(); ++f) {
    const Status s = f < 4 ? exporter.SkipFrame(frames[f]) : exporter.AddFrame(frames[f]);
    ASSERT_TRUE(s.ok()) << s.message();
  }
  std::string bytes;
  GltfStats stats;
  ASSERT_TRUE(exporter.Finish(&bytes, &stats).ok());
  EXPECT_EQ(stats.frames, 7);
  EXPECT_EQ(stats.file_bytes, bytes.size());
}

// The CLI.
TEST(gltf_cli, RefusesAnOutputThatIsNotGlbOrGltf) {
  const test::CmdResult e = test::Guidesim(
      "export " + test::ShellQuote(std::string(GUIDESIM_SOURCE_DIR) + "/scenes/demo.yaml") +
      " -o /tmp/shot.obj");
  EXPECT_EQ(e.status, 2);
  EXPECT_EQ(e.err, "guidesim export: error: -o: expected a .glb or .gltf file, got "
                   "'/tmp/shot.obj'\n");
  EXPECT_FALSE(std::filesystem::exists("/tmp/shot.obj"));
}

TEST(gltf_cli, SceneErrorsAreReportedWithTheirLine) {
  const std::filesystem::path dir = test::Scratch();
  const std::string scene = (dir / "bad.yaml").string();
  {
    std::ofstream out(scene);
    out << "guidesim: 1\nduration: 1\nbodies:\n  - name: a\n    shape: {sphere: {radius: -1}}\n";
  }
  const test::CmdResult r = test::Guidesim("export " + test::ShellQuote(scene) + " -o " +
                                           test::ShellQuote((dir / "x.glb").string()));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("bad.yaml:5:"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "x.glb"));
}

TEST(gltf_cli, BadFramesAndMissingOutput) {
  const std::string scene =
      test::ShellQuote(std::string(GUIDESIM_SOURCE_DIR) + "/scenes/demo.yaml");
  const test::CmdResult frames = test::Guidesim("export " + scene + " -o /tmp/x.glb --frames 5:2");
  EXPECT_EQ(frames.status, 2);
  EXPECT_EQ(frames.err, "guidesim export: error: --frames: 5:2 is outside the scene's frames "
                        "0:120 (A <= B required)\n");
  const test::CmdResult missing = test::Guidesim("export " + scene);
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.err.find("--output is required"), std::string::npos) << missing.err;
}

TEST(gltf_cli, WritesTheFileAndTheSummaryLine) {
  const std::filesystem::path dir = test::Scratch();
  const std::string out = (dir / "shot.gltf").string();
  const test::CmdResult r = test::Guidesim(
      "export " + test::ShellQuote(std::string(GUIDESIM_SOURCE_DIR) + "/scenes/demo.yaml") +
      " -o " + test::ShellQuote(out) + " --frames :30");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string prefix = "export: 31 frames, 6 bodies, " +
                             std::to_string(std::filesystem::file_size(out)) + " bytes -> " + out +
                             " (";
  EXPECT_EQ(r.out.substr(0, prefix.size()), prefix) << r.out;
  EXPECT_EQ(r.out.substr(r.out.size() - 4), " s)\n");
  // Nothing but the file in the folder (the temporary file was renamed).
  int files = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1);
}

TEST(gltf_cli, FromTheCacheTheSameBytesAsBySimulating) {
  const std::filesystem::path dir = test::Scratch();
  const std::string scene =
      test::ShellQuote(std::string(GUIDESIM_SOURCE_DIR) + "/scenes/examples/knocked.yaml");
  const std::string cache = test::ShellQuote((dir / "shot.gscache").string());
  ASSERT_EQ(test::Guidesim("simulate " + scene + " --cache " + cache + " -q").status, 0);
  const std::string a = (dir / "a.glb").string(), b = (dir / "b.glb").string();
  const test::CmdResult from_cache =
      test::Guidesim("export " + scene + " --cache " + cache + " -o " + test::ShellQuote(a));
  ASSERT_EQ(from_cache.status, 0) << from_cache.err;
  const test::CmdResult simulated = test::Guidesim("export " + scene + " -o " + test::ShellQuote(b));
  ASSERT_EQ(simulated.status, 0) << simulated.err;
  const std::string bytes = test::Slurp(a);
  EXPECT_GT(bytes.size(), 1000u);
  EXPECT_EQ(bytes.substr(0, 4), "glTF");
  EXPECT_TRUE(bytes == test::Slurp(b));
  // Another scene's cache: refused, nothing written.
  const std::string c = (dir / "c.glb").string();
  const test::CmdResult other = test::Guidesim(
      "export " + test::ShellQuote(std::string(GUIDESIM_SOURCE_DIR) + "/scenes/demo.yaml") +
      " --cache " + cache + " -o " + test::ShellQuote(c));
  EXPECT_EQ(other.status, 1);
  EXPECT_NE(other.err.find("was made from another scene"), std::string::npos) << other.err;
  EXPECT_NE(other.err.find("'" + c + "' not written"), std::string::npos) << other.err;
  EXPECT_FALSE(std::filesystem::exists(c));
}

}  // namespace
}  // namespace guidesim
