#pragma once
// Scene builders shared by the renderer tests, the preview tool and the render benchmark.
// They build Models directly (no YAML loader).
#include <cmath>
#include <cstdlib>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "render/renderer.h"
#include "scene/model.h"
#include "snapshot/snapshot.h"

namespace guidesim::testing {

// "#rrggbb" -> Color.
inline Color Hex(const char* hex) {
  const unsigned long v = std::strtoul(hex + 1, nullptr, 16);
  return Color{static_cast<double>((v >> 16) & 0xff) / 255.0,
               static_cast<double>((v >> 8) & 0xff) / 255.0,
               static_cast<double>(v & 0xff) / 255.0};
}

inline Material MakeMaterial(const char* hex, double specular = 0.3, double shininess = 32) {
  Material m;
  m.color = Hex(hex);
  m.specular = specular;
  m.shininess = shininess;
  return m;
}

inline Material CheckerMaterial(const char* a = "#dddddd", const char* b = "#999999",
                                double size = 1.0) {
  Material m;
  m.color = Hex(a);
  m.checker = true;
  m.checker_color = Hex(b);
  m.checker_size = size;
  m.specular = 0.1;
  m.shininess = 16;
  return m;
}

// The scene format's default lights: ambient 0.3 plus one directional light with shadows.
inline std::vector<Light> DefaultLights() {
  Light ambient;
  ambient.type = LightType::kAmbient;
  ambient.intensity = 0.3;
  Light sun;
  sun.type = LightType::kDirectional;
  sun.direction = Vec3(-0.4, -1, -0.3).normalized();
  sun.intensity = 1.0;
  sun.shadows = true;
  return {ambient, sun};
}

inline int AddMaterial(Model* model, const Material& material) {
  model->materials.push_back(material);
  return static_cast<int>(model->materials.size()) - 1;
}

inline Body& AddBody(Model* model, const std::string& name, const Shape& shape,
                     const Vec3& position, int material,
                     const Quat& rotation = Quat::Identity()) {
  Body body;
  body.name = name;
  body.shape = shape;
  body.position = position;
  body.rotation = rotation;
  body.material = material;
  model->bodies.push_back(body);
  return model->bodies.back();
}

inline Shape Sphere(double r) {
  Shape s;
  s.kind = ShapeKind::kSphere;
  s.radius = r;
  return s;
}
inline Shape Box(const Vec3& size) {
  Shape s;
  s.kind = ShapeKind::kBox;
  s.size = size;
  return s;
}
inline Shape Capsule(double r, double length) {
  Shape s;
  s.kind = ShapeKind::kCapsule;
  s.radius = r;
  s.length = length;
  return s;
}
inline Shape Cylinder(double r, double length) {
  Shape s;
  s.kind = ShapeKind::kCylinder;
  s.radius = r;
  s.length = length;
  return s;
}
inline Shape Plane(const Vec3& normal = Vec3::UnitY(), double offset = 0) {
  Shape s;
  s.kind = ShapeKind::kPlane;
  s.normal = normal;
  s.offset = offset;
  return s;
}

inline Body& AddGround(Model* model, int material) {
  Body& ground = AddBody(model, "ground", Plane(), Vec3::Zero(), material);
  ground.is_static = true;
  return ground;
}

inline Quat AxisAngle(double degrees, const Vec3& axis) {
  return Quat(Eigen::AngleAxisd(DegToRad(degrees), axis.normalized()));
}

// The poses of the bodies at t = 0.
inline std::vector<BodyPose> InitialPoses(const Model& model) {
  std::vector<BodyPose> poses;
  for (const Body& body : model.bodies) poses.push_back({body.position, body.rotation, true});
  return poses;
}

// A snapshot of frame `frame` with the bodies at `poses` (no overlay marks, no meshes).
inline FrameSnapshot Snapshot(std::vector<BodyPose> poses, std::int64_t frame = 0) {
  FrameSnapshot snapshot;
  snapshot.frame = frame;
  snapshot.poses = std::move(poses);
  return snapshot;
}

// The snapshot of frame 0 with the bodies at their initial poses.
inline FrameSnapshot InitialSnapshot(const Model& model) { return Snapshot(InitialPoses(model)); }

// A sphere, a box, a capsule and a cylinder (plus a small compound) over a checker plane,
// default lights.
inline Model BasicScene(int width, int height, int samples = 4) {
  Model model;
  model.name = "basic";
  model.render.width = width;
  model.render.height = height;
  model.render.samples = samples;
  model.render.background_top = Hex("#8fb4dc");
  model.render.background_bottom = Hex("#dfe9f3");
  model.camera.position = Vec3(1.0, 3.2, 7.5);
  model.camera.look_at = Vec3(0, 0.6, 0);
  model.camera.fov = DegToRad(45);
  model.lights = DefaultLights();
  const int floor = AddMaterial(&model, CheckerMaterial());
  const int red = AddMaterial(&model, MakeMaterial("#cc3333"));
  const int blue = AddMaterial(&model, MakeMaterial("#3366cc", 0.4, 64));
  const int yellow = AddMaterial(&model, MakeMaterial("#e0b030"));
  const int green = AddMaterial(&model, MakeMaterial("#44aa55", 0.2, 24));
  AddGround(&model, floor);
  AddBody(&model, "sphere", Sphere(0.6), Vec3(-1.8, 0.6, 0.2), red);
  AddBody(&model, "box", Box(Vec3(1.0, 1.0, 1.0)), Vec3(0, 0.5, -0.4), blue,
          AxisAngle(30, Vec3::UnitY()));
  AddBody(&model, "capsule", Capsule(0.3, 1.0), Vec3(1.7, 0.8, 0.3), yellow);
  AddBody(&model, "cylinder", Cylinder(0.4, 0.8), Vec3(0.4, 0.4, 1.6), green);
  // A lying capsule floating above the ground, so a shadow falls apart from its caster.
  AddBody(&model, "floating", Capsule(0.15, 0.8), Vec3(2.4, 1.3, 1.9), yellow,
          AxisAngle(90, Vec3::UnitZ()) * AxisAngle(20, Vec3::UnitX()));
  // A dumbbell: a compound of two spheres and a cylinder bar along the body's X axis.
  Shape dumbbell;
  dumbbell.kind = ShapeKind::kCompound;
  dumbbell.children.push_back({Sphere(0.22), Vec3(-0.45, 0, 0), Quat::Identity()});
  dumbbell.children.push_back({Sphere(0.22), Vec3(0.45, 0, 0), Quat::Identity()});
  dumbbell.children.push_back({Cylinder(0.07, 0.9), Vec3::Zero(), AxisAngle(90, Vec3::UnitZ())});
  AddBody(&model, "dumbbell", dumbbell, Vec3(-1.3, 0.22, 2.0), green,
          AxisAngle(-35, Vec3::UnitY()));
  return model;
}

// About 50 mixed primitives over a checker plane, for the benchmark and the preview.
inline Model ManyPrimitivesScene(int width, int height, int samples = 4, int count = 49) {
  Model model;
  model.name = "many";
  model.render.width = width;
  model.render.height = height;
  model.render.samples = samples;
  model.render.background_top = Hex("#8fb4dc");
  model.render.background_bottom = Hex("#dfe9f3");
  model.camera.position = Vec3(0, 7, 14);
  model.camera.look_at = Vec3(0, 0.5, 0);
  model.camera.fov = DegToRad(45);
  model.lights = DefaultLights();
  const int floor = AddMaterial(&model, CheckerMaterial());
  const char* colors[] = {"#cc3333", "#3366cc", "#e0b030", "#44aa55", "#aa55cc", "#ee8844"};
  std::vector<int> materials;
  for (const char* c : colors) materials.push_back(AddMaterial(&model, MakeMaterial(c)));
  AddGround(&model, floor);
  const int side = static_cast<int>(std::ceil(std::sqrt(count)));
  for (int i = 0; i < count; ++i) {
    const double x = (i % side - 0.5 * (side - 1)) * 1.6;
    const double z = (i / side - 0.5 * (side - 1)) * 1.6;
    const double lift = 0.4 * (i % 3);  // some float, so shadows fall apart from casters
    const int material = materials[static_cast<size_t>(i) % materials.size()];
    const Quat spin = AxisAngle(17.0 * i, Vec3(0.3, 1, 0.2));
    const std::string name = "b" + std::to_string(i);
    switch (i % 4) {
      case 0: AddBody(&model, name, Sphere(0.45), Vec3(x, 0.45 + lift, z), material); break;
      case 1: AddBody(&model, name, Box(Vec3(0.8, 0.6, 0.7)), Vec3(x, 0.6 + lift, z), material,
                      spin); break;
      case 2: AddBody(&model, name, Capsule(0.25, 0.7), Vec3(x, 0.7 + lift, z), material,
                      spin); break;
      default: AddBody(&model, name, Cylinder(0.35, 0.7), Vec3(x, 0.6 + lift, z), material,
                       spin); break;
    }
  }
  return model;
}

}  // namespace guidesim::testing
