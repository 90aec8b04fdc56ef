// Tests of the scene reader: every mistake is reported with its message and position, and a
// scene using every key of format v1 loads with every value, default and unit conversion.
#include "scene/loader.h"
#include "scene_text.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

namespace guidesim {
namespace {

namespace fs = std::filesystem;

constexpr double kEps = 1e-12;

LoadResult Load(const std::string& text, bool check_supported = false,
                const std::string& base_dir = "") {
  LoadOptions options;
  options.check_supported = check_supported;
  return LoadSceneFromString(text, "scene.yaml", base_dir, options);
}

using test::ExpectOneError;
using test::LineOf;

const char* const kHeader = "guidesim: 1\nduration: 2\n";

// A scene with one body around `body_lines` (indented by 4 spaces, after `- name: ball`).
std::string OneBody(const std::string& body_lines) {
  return std::string(kHeader) + "bodies:\n  - name: ball\n" + body_lines;
}

// ---- minimal scene and defaults ----------------------------------------------------------

TEST(scene_loader, MinimalSceneGetsDefaults) {
  const LoadResult r = Load("guidesim: 1\nduration: 2.5\n");
  ASSERT_TRUE(r.model) << r.diagnostics.Format();
  const Model& m = *r.model;
  EXPECT_EQ(m.file, "scene.yaml");
  EXPECT_EQ(m.name, "scene");
  EXPECT_DOUBLE_EQ(m.duration, 2.5);
  EXPECT_DOUBLE_EQ(m.timestep, 0.02);
  EXPECT_EQ(m.substeps, 10);
  EXPECT_DOUBLE_EQ(m.fps, 30);
  EXPECT_TRUE(m.gravity.isApprox(Vec3(0, -9.81, 0)));
  EXPECT_EQ(m.render.width, 1280);
  EXPECT_EQ(m.render.height, 720);
  EXPECT_EQ(m.render.samples, 4);
  EXPECT_TRUE(m.render.shadows);
  EXPECT_TRUE(m.render.overlay.empty());
  EXPECT_FALSE(m.render.overlay_loc);
  EXPECT_TRUE(m.camera.position.isApprox(Vec3(0, 3, 12)));
  EXPECT_TRUE(m.camera.look_at.isApprox(Vec3(0, 0, 0)));
  EXPECT_EQ(m.camera.follow_index, -1);
  EXPECT_NEAR(m.camera.fov, 45 * kPi / 180, kEps);
  // Default lights: ambient 0.3 white, one directional [-0.4, -1, -0.3] with shadows.
  ASSERT_EQ(m.lights.size(), 2u);
  EXPECT_EQ(m.lights[0].type, LightType::kAmbient);
  EXPECT_DOUBLE_EQ(m.lights[0].intensity, 0.3);
  EXPECT_DOUBLE_EQ(m.lights[0].color.r, 1.0);
  EXPECT_EQ(m.lights[1].type, LightType::kDirectional);
  EXPECT_DOUBLE_EQ(m.lights[1].intensity, 1.0);
  EXPECT_TRUE(m.lights[1].shadows);
  EXPECT_TRUE(m.lights[1].direction.isApprox(Vec3(-0.4, -1, -0.3).normalized()));
  EXPECT_NEAR(m.lights[1].direction.norm(), 1.0, kEps);
  EXPECT_TRUE(m.bodies.empty());
  EXPECT_TRUE(m.materials.empty());  // no body needs the default material
  EXPECT_TRUE(m.joints.empty());
}

TEST(scene_loader, BodyWithoutMaterialGetsTheDefaultMaterial) {
  const LoadResult r = Load(OneBody("    shape: {sphere: {radius: 0.5}}\n"
                                    "  - name: box2\n"
                                    "    shape: {box: {size: [1, 2, 3]}}\n"));
  ASSERT_TRUE(r.model) << r.diagnostics.Format();
  const Model& m = *r.model;
  ASSERT_EQ(m.materials.size(), 1u);
  EXPECT_EQ(m.bodies[0].material, 0);
  EXPECT_EQ(m.bodies[1].material, 0);
  EXPECT_DOUBLE_EQ(m.materials[0].color.r, 0.8);
  EXPECT_DOUBLE_EQ(m.materials[0].specular, 0.2);
  EXPECT_DOUBLE_EQ(m.materials[0].shininess, 32);
  const Body& b = m.bodies[0];
  EXPECT_FALSE(b.is_static);
  EXPECT_DOUBLE_EQ(b.density, 1000);
  EXPECT_FALSE(b.mass);
  EXPECT_DOUBLE_EQ(b.friction, 0.5);
  EXPECT_DOUBLE_EQ(b.restitution, 0.2);
  EXPECT_TRUE(b.rotation.isApprox(Quat::Identity()));
  EXPECT_FALSE(b.spawn_time_loc);
  EXPECT_EQ(b.shape.kind, ShapeKind::kSphere);
  EXPECT_DOUBLE_EQ(b.shape.radius, 0.5);
  EXPECT_EQ(b.shape.loc.line, 5);
  EXPECT_EQ(b.loc.line, 4);
  EXPECT_EQ(m.FindBody("box2"), 1);
}

TEST(scene_loader, EmptyLightListMeansNoLights) {
  const LoadResult r = Load(std::string(kHeader) + "lights: []\n");
  ASSERT_TRUE(r.model) << r.diagnostics.Format();
  EXPECT_TRUE(r.model->lights.empty());
}

TEST(scene_loader, BackgroundGradientAndHexColours) {
  const LoadResult r =
      Load(std::string(kHeader) +
           "render: {background: {top: \"#FF0000\", bottom: [0, 0.5, 1]}}\n");
  ASSERT_TRUE(r.model) << r.diagnostics.Format();
  EXPECT_DOUBLE_EQ(r.model->render.background_top.r, 1.0);
  EXPECT_DOUBLE_EQ(r.model->render.background_top.g, 0.0);
  EXPECT_DOUBLE_EQ(r.model->render.background_bottom.g, 0.5);
  EXPECT_DOUBLE_EQ(r.model->render.background_bottom.b, 1.0);

  const LoadResult single = Load(std::string(kHeader) + "render: {background: \"#336699\"}\n");
  ASSERT_TRUE(single.model) << single.diagnostics.Format();
  EXPECT_DOUBLE_EQ(single.model->render.background_top.g, 0x66 / 255.0);
  EXPECT_DOUBLE_EQ(single.model->render.background_bottom.g, 0x66 / 255.0);
}

TEST(scene_loader, CameraFollowSetsIndexAndForwardReferencesWork) {
  const LoadResult r = Load(std::string(kHeader) +
                            "camera: {follow: b2}\n"
                            "bodies:\n"
                            "  - {name: b1, shape: {sphere: {radius: 1}}}\n"
                            "  - {name: b2, shape: {sphere: {radius: 1}}}\n");
  ASSERT_TRUE(r.model) << r.diagnostics.Format();
  EXPECT_EQ(r.model->camera.follow, "b2");
  EXPECT_EQ(r.model->camera.follow_index, 1);
}

// ---- the full scene: every key -------------------------------------------------------------

class scene_files : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("guidesim_scene_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
            "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_ / "assets");
    // Meshes are read when the scene loads: small closed tetrahedra (OBJ and ASCII STL).
    std::ofstream(dir_ / "assets" / "bird.obj")
        << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
    std::ofstream(dir_ / "assets" / "rock.stl")
        << "solid x\n"
           "facet normal 0 0 -1\nouter loop\nvertex 0 0 0\nvertex 0 1 0\nvertex 1 0 0\n"
           "endloop\nendfacet\n"
           "facet normal 0 -1 0\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 0 1\n"
           "endloop\nendfacet\n"
           "facet normal -1 0 0\nouter loop\nvertex 0 0 0\nvertex 0 0 1\nvertex 0 1 0\n"
           "endloop\nendfacet\n"
           "facet normal 1 1 1\nouter loop\nvertex 1 0 0\nvertex 0 1 0\nvertex 0 0 1\n"
           "endloop\nendfacet\n"
           "endsolid x\n";
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  fs::path dir_;
};

const char* const kFullScene = R"(guidesim: 1
name: flock
duration: 8.0
timestep: 0.01
substeps: 20
fps: 24
gravity: [0, -3.5, 0]
render:
  width: 640
  height: 480
  samples: 2
  background: {top: "#a8c8e8", bottom: [1, 1, 1]}
  shadows: false
  overlay: [paths, targets, trails, forces, contacts]
camera:
  position: [1, 2, 10]
  look_at: [0, 1, 0]
  up: [0, 2, 0]
  fov: 60
lights:
  - {type: ambient, color: "#ffffff", intensity: 0.25}
  - {type: directional, direction: [0, -2, 0], color: [1, 0.5, 0], intensity: 1.5, shadows: false}
  - {type: point, position: [0, 5, 0], color: "#ffeecc", intensity: 20}
materials:
  red:   {color: "#cc3333", specular: 0.3, shininess: 16}
  floor: {color: "#dddddd", checker: {color: "#999999", size: 0.5}}
bodies:
  - name: ground
    type: static
    shape: {plane: {normal: [0, 2, 0], offset: -1}}
    friction: 0.8
    restitution: 0.1
    material: floor
  - name: bird
    type: dynamic
    shape: {sphere: {radius: 0.3}}
    density: 500
    position: [-6, 2, 0]
    rotation: {axis: [0, 2, 0], angle: 90}
    velocity: [1, 0, 0]
    angular_velocity: [0, 180, 0]
    friction: 0.4
    restitution: 0.5
    material: red
    spawn_time: 0.5
    visual: {mesh: {file: assets/bird.obj, scale: 2.0}, position: [0, 0.1, 0], rotation: {quaternion: [2, 0, 0, 0]}}
    actuators:
      translation:
        max_force: 40
        alpha: 0.3
        basic_distance: 0.5
        compensate: false
        tension: 0.25
        loop: true
        keys: [[-6, 2, 0], [0, 3, 0], [6, 2, 0]]
      rotation:
        max_torque: 5
        alpha: 0.4
        basic_angle: 10
        compensate: false
        loop: true
        relative_to: crate
        keys:
          - {axis: [1, 0, 0], angle: 30}
          - {quaternion: [0, 0, 0, 3]}
  - name: crate
    shape: {box: {size: [1, 2, 3]}}
    mass: 2.5
    material: {color: [0, 1, 0], specular: 0.1, shininess: 8, checker: {}}
  - name: pill
    shape: {capsule: {radius: 0.2, length: 1.0}}
    rotation: {quaternion: [0, 0, 0, 2]}
  - name: can
    shape: {cylinder: {radius: 0.25, length: 0.75}}
  - name: rock
    type: static
    shape: {mesh: {file: assets/rock.stl, scale: [1, 2, 3], collision: mesh}}
  - name: toy
    shape:
      compound:
        - {shape: {sphere: {radius: 0.1}}, position: [0, 1, 0], rotation: {axis: [0, 0, 1], angle: 180}}
        - shape: {mesh: {file: assets/bird.obj}}
  - name: jelly
    shape: {sphere: {radius: 1}}
    deformable: {thickness: 0.1, stiffness: 100}
joints:
  - type: hinge
    bodies: [bird, crate]
    anchor: [0.1, 2.0, 0.15]
    axis: [3, 0, 0]
    limits: [-50, 50]
  - type: ball
    bodies: [crate, pill]
    anchor: [0, 1, 0]
    cone: 30
  - type: fixed
    bodies: [pill, can]
)";

TEST_F(scene_files, EveryKeyLoadsWithEveryValue) {
  const LoadResult r = Load(kFullScene, /*check_supported=*/false, dir_.string());
  ASSERT_TRUE(r.model) << r.diagnostics.Format();
  const Model& m = *r.model;
  EXPECT_EQ(m.name, "flock");
  EXPECT_DOUBLE_EQ(m.duration, 8.0);
  EXPECT_DOUBLE_EQ(m.timestep, 0.01);
  EXPECT_EQ(m.substeps, 20);
  EXPECT_DOUBLE_EQ(m.fps, 24);
  EXPECT_TRUE(m.gravity.isApprox(Vec3(0, -3.5, 0)));

  EXPECT_EQ(m.render.width, 640);
  EXPECT_EQ(m.render.height, 480);
  EXPECT_EQ(m.render.samples, 2);
  EXPECT_NEAR(m.render.background_top.r, 0xa8 / 255.0, kEps);
  EXPECT_NEAR(m.render.background_top.g, 0xc8 / 255.0, kEps);
  EXPECT_NEAR(m.render.background_top.b, 0xe8 / 255.0, kEps);
  EXPECT_DOUBLE_EQ(m.render.background_bottom.r, 1.0);
  EXPECT_FALSE(m.render.shadows);
  const std::vector<Overlay> overlays = {Overlay::kPaths, Overlay::kTargets, Overlay::kTrails,
                                         Overlay::kForces, Overlay::kContacts};
  EXPECT_EQ(m.render.overlay, overlays);
  ASSERT_TRUE(m.render.overlay_loc);
  EXPECT_EQ(m.render.overlay_loc->line, 14);

  EXPECT_TRUE(m.camera.position.isApprox(Vec3(1, 2, 10)));
  EXPECT_TRUE(m.camera.look_at.isApprox(Vec3(0, 1, 0)));
  EXPECT_TRUE(m.camera.up.isApprox(Vec3(0, 1, 0)));  // normalised
  EXPECT_TRUE(m.camera.follow.empty());
  EXPECT_NEAR(m.camera.fov, kPi / 3, kEps);  // 60 degrees

  ASSERT_EQ(m.lights.size(), 3u);
  EXPECT_EQ(m.lights[0].type, LightType::kAmbient);
  EXPECT_DOUBLE_EQ(m.lights[0].intensity, 0.25);
  EXPECT_EQ(m.lights[1].type, LightType::kDirectional);
  EXPECT_TRUE(m.lights[1].direction.isApprox(Vec3(0, -1, 0)));  // normalised
  EXPECT_DOUBLE_EQ(m.lights[1].color.g, 0.5);
  EXPECT_DOUBLE_EQ(m.lights[1].intensity, 1.5);
  EXPECT_FALSE(m.lights[1].shadows);
  EXPECT_EQ(m.lights[2].type, LightType::kPoint);
  EXPECT_TRUE(m.lights[2].position.isApprox(Vec3(0, 5, 0)));
  EXPECT_NEAR(m.lights[2].color.g, 0xee / 255.0, kEps);
  EXPECT_DOUBLE_EQ(m.lights[2].intensity, 20);

  // Materials: named first (file order), then inline ones, then the default.
  ASSERT_EQ(m.materials.size(), 4u);
  EXPECT_EQ(m.materials[0].name, "red");
  EXPECT_NEAR(m.materials[0].color.r, 0xcc / 255.0, kEps);
  EXPECT_DOUBLE_EQ(m.materials[0].specular, 0.3);
  EXPECT_DOUBLE_EQ(m.materials[0].shininess, 16);
  EXPECT_FALSE(m.materials[0].checker);
  EXPECT_EQ(m.materials[1].name, "floor");
  EXPECT_TRUE(m.materials[1].checker);
  EXPECT_NEAR(m.materials[1].checker_color.r, 0x99 / 255.0, kEps);
  EXPECT_DOUBLE_EQ(m.materials[1].checker_size, 0.5);
  EXPECT_EQ(m.materials[2].name, "");  // crate's inline material
  EXPECT_DOUBLE_EQ(m.materials[2].color.g, 1.0);
  EXPECT_DOUBLE_EQ(m.materials[2].specular, 0.1);
  EXPECT_DOUBLE_EQ(m.materials[2].shininess, 8);
  EXPECT_TRUE(m.materials[2].checker);
  EXPECT_DOUBLE_EQ(m.materials[2].checker_size, 1.0);
  EXPECT_DOUBLE_EQ(m.materials[2].checker_color.r, 0.6);
  EXPECT_DOUBLE_EQ(m.materials[3].color.r, 0.8);  // the default

  ASSERT_EQ(m.bodies.size(), 8u);
  const Body& ground = m.bodies[0];
  EXPECT_EQ(ground.name, "ground");
  EXPECT_TRUE(ground.is_static);
  EXPECT_EQ(ground.shape.kind, ShapeKind::kPlane);
  EXPECT_TRUE(ground.shape.normal.isApprox(Vec3(0, 1, 0)));  // normalised
  EXPECT_DOUBLE_EQ(ground.shape.offset, -1);
  EXPECT_DOUBLE_EQ(ground.friction, 0.8);
  EXPECT_DOUBLE_EQ(ground.restitution, 0.1);
  EXPECT_EQ(ground.material, 1);

  const Body& bird = m.bodies[1];
  EXPECT_FALSE(bird.is_static);
  EXPECT_EQ(bird.shape.kind, ShapeKind::kSphere);
  EXPECT_DOUBLE_EQ(bird.shape.radius, 0.3);
  EXPECT_DOUBLE_EQ(bird.density, 500);
  EXPECT_FALSE(bird.mass);
  EXPECT_TRUE(bird.position.isApprox(Vec3(-6, 2, 0)));
  // 90 degrees about +Y (axis normalised): x maps to -z.
  EXPECT_TRUE((bird.rotation * Vec3(1, 0, 0)).isApprox(Vec3(0, 0, -1), 1e-12));
  EXPECT_NEAR(bird.rotation.norm(), 1.0, kEps);
  EXPECT_TRUE(bird.velocity.isApprox(Vec3(1, 0, 0)));
  EXPECT_NEAR(bird.angular_velocity.y(), kPi, kEps);  // 180 deg/s -> pi rad/s
  EXPECT_DOUBLE_EQ(bird.friction, 0.4);
  EXPECT_DOUBLE_EQ(bird.restitution, 0.5);
  EXPECT_EQ(bird.material, 0);
  EXPECT_DOUBLE_EQ(bird.spawn_time, 0.5);
  ASSERT_TRUE(bird.spawn_time_loc);
  EXPECT_EQ(bird.spawn_time_loc->line, LineOf(kFullScene, "spawn_time:"));
  ASSERT_TRUE(bird.visual);
  EXPECT_EQ(fs::path(bird.visual->mesh.file), (dir_ / "assets" / "bird.obj").lexically_normal());
  EXPECT_TRUE(bird.visual->mesh.scale.isApprox(Vec3(2, 2, 2)));
  EXPECT_TRUE(bird.visual->position.isApprox(Vec3(0, 0.1, 0)));
  EXPECT_TRUE(bird.visual->rotation.isApprox(Quat::Identity()));  // [2,0,0,0] normalised
  ASSERT_TRUE(bird.actuators_loc);
  ASSERT_TRUE(bird.translation);
  const TranslationActuator& t = *bird.translation;
  EXPECT_DOUBLE_EQ(t.max_force, 40);
  EXPECT_DOUBLE_EQ(t.alpha, 0.3);
  EXPECT_DOUBLE_EQ(t.basic_distance, 0.5);
  EXPECT_FALSE(t.compensate);
  EXPECT_DOUBLE_EQ(t.tension, 0.25);
  EXPECT_TRUE(t.loop);
  ASSERT_EQ(t.keys.size(), 3u);
  EXPECT_TRUE(t.keys[2].isApprox(Vec3(6, 2, 0)));
  ASSERT_TRUE(bird.rotation_actuator);
  const RotationActuator& ra = *bird.rotation_actuator;
  EXPECT_DOUBLE_EQ(ra.max_torque, 5);
  EXPECT_DOUBLE_EQ(ra.alpha, 0.4);
  EXPECT_NEAR(ra.basic_angle, 10 * kPi / 180, kEps);
  EXPECT_FALSE(ra.compensate);
  EXPECT_TRUE(ra.loop);
  EXPECT_EQ(ra.relative_to, "crate");
  EXPECT_EQ(ra.relative_to_index, 2);
  ASSERT_EQ(ra.keys.size(), 2u);
  EXPECT_NEAR(ra.keys[0].w(), std::cos(kPi / 12), kEps);  // 30 degrees about x
  EXPECT_NEAR(ra.keys[0].x(), std::sin(kPi / 12), kEps);
  EXPECT_NEAR(ra.keys[1].z(), 1.0, kEps);  // [0, 0, 0, 3] normalised
  EXPECT_FALSE(bird.deformable);

  const Body& crate = m.bodies[2];
  EXPECT_EQ(crate.shape.kind, ShapeKind::kBox);
  EXPECT_TRUE(crate.shape.size.isApprox(Vec3(1, 2, 3)));
  ASSERT_TRUE(crate.mass);
  EXPECT_DOUBLE_EQ(*crate.mass, 2.5);
  EXPECT_EQ(crate.material, 2);

  const Body& pill = m.bodies[3];
  EXPECT_EQ(pill.shape.kind, ShapeKind::kCapsule);
  EXPECT_DOUBLE_EQ(pill.shape.radius, 0.2);
  EXPECT_DOUBLE_EQ(pill.shape.length, 1.0);
  EXPECT_NEAR(pill.rotation.z(), 1.0, kEps);
  EXPECT_EQ(pill.material, 3);  // default material

  const Body& can = m.bodies[4];
  EXPECT_EQ(can.shape.kind, ShapeKind::kCylinder);
  EXPECT_DOUBLE_EQ(can.shape.radius, 0.25);
  EXPECT_DOUBLE_EQ(can.shape.length, 0.75);

  const Body& rock = m.bodies[5];
  EXPECT_EQ(rock.shape.kind, ShapeKind::kMesh);
  EXPECT_EQ(fs::path(rock.shape.mesh.file), (dir_ / "assets" / "rock.stl").lexically_normal());
  EXPECT_TRUE(rock.shape.mesh.scale.isApprox(Vec3(1, 2, 3)));
  EXPECT_EQ(rock.shape.mesh.collision, MeshRef::Collision::kMesh);

  const Body& toy = m.bodies[6];
  EXPECT_EQ(toy.shape.kind, ShapeKind::kCompound);
  ASSERT_EQ(toy.shape.children.size(), 2u);
  EXPECT_EQ(toy.shape.children[0].shape.kind, ShapeKind::kSphere);
  EXPECT_TRUE(toy.shape.children[0].position.isApprox(Vec3(0, 1, 0)));
  EXPECT_TRUE((toy.shape.children[0].rotation * Vec3(1, 0, 0)).isApprox(Vec3(-1, 0, 0), 1e-12));
  EXPECT_EQ(toy.shape.children[1].shape.kind, ShapeKind::kMesh);
  EXPECT_EQ(toy.shape.children[1].shape.mesh.collision, MeshRef::Collision::kHull);
  EXPECT_TRUE(toy.shape.children[1].shape.mesh.scale.isApprox(Vec3(1, 1, 1)));

  const Body& jelly = m.bodies[7];
  ASSERT_TRUE(jelly.deformable);
  EXPECT_EQ(jelly.deformable->loc.line, LineOf(kFullScene, "deformable:"));
  EXPECT_DOUBLE_EQ(jelly.deformable->thickness, 0.1);
  EXPECT_DOUBLE_EQ(jelly.deformable->stiffness, 100);

  ASSERT_EQ(m.joints.size(), 3u);
  const Joint& hinge = m.joints[0];
  EXPECT_EQ(hinge.type, JointType::kHinge);
  EXPECT_EQ(hinge.bodies[0], 1);
  EXPECT_EQ(hinge.bodies[1], 2);
  ASSERT_TRUE(hinge.anchor);
  EXPECT_TRUE(hinge.anchor->isApprox(Vec3(0.1, 2.0, 0.15)));
  ASSERT_TRUE(hinge.axis);
  EXPECT_TRUE(hinge.axis->isApprox(Vec3(1, 0, 0)));  // normalised
  ASSERT_TRUE(hinge.limits);
  EXPECT_NEAR((*hinge.limits)[0], -50 * kPi / 180, kEps);
  EXPECT_NEAR((*hinge.limits)[1], 50 * kPi / 180, kEps);
  const Joint& ball = m.joints[1];
  EXPECT_EQ(ball.type, JointType::kBall);
  ASSERT_TRUE(ball.cone);
  EXPECT_NEAR(*ball.cone, kPi / 6, kEps);
  EXPECT_FALSE(ball.axis);
  const Joint& fixed = m.joints[2];
  EXPECT_EQ(fixed.type, JointType::kFixed);
  EXPECT_EQ(fixed.bodies[0], 3);
  EXPECT_EQ(fixed.bodies[1], 4);
  EXPECT_FALSE(fixed.anchor);
}

TEST_F(scene_files, EveryPartIsSupported) {
  // Nothing of format v1 is refused any more: deformable bodies (the last) since issue 11.
  const LoadResult r = Load(kFullScene, /*check_supported=*/true, dir_.string());
  ASSERT_TRUE(r.model) << r.diagnostics.Format();
  EXPECT_EQ(r.diagnostics.Total(), 0) << r.diagnostics.Format();
  ASSERT_TRUE(r.model->bodies[7].deformable);
}

TEST_F(scene_files, SupportedSceneLoadsWithChecksOn) {
  const LoadResult r = Load(OneBody("    shape: {sphere: {radius: 1}}\n"), true, dir_.string());
  EXPECT_TRUE(r.model) << r.diagnostics.Format();
}

TEST_F(scene_files, SpawnTimeIsAccepted) {
  const LoadResult r =
      Load(OneBody("    shape: {sphere: {radius: 1}}\n    spawn_time: 1.5\n"), true);
  ASSERT_TRUE(r.model) << r.diagnostics.Format();
  EXPECT_DOUBLE_EQ(r.model->bodies[0].spawn_time, 1.5);
  const LoadResult bad =
      Load(OneBody("    shape: {sphere: {radius: 1}}\n    spawn_time: -1\n"), true);
  EXPECT_FALSE(bad.model);
  EXPECT_NE(bad.diagnostics.Format().find("scene.yaml:6:17: error: body 'ball': spawn_time"),
            std::string::npos)
      << bad.diagnostics.Format();
}

TEST_F(scene_files, MeshFileResolvesAgainstTheSceneFolder) {
  const fs::path scene = dir_ / "rocks.yaml";
  std::ofstream(scene) << kHeader
                       << "bodies:\n"
                          "  - name: rock\n"
                          "    type: static\n"
                          "    shape: {mesh: {file: assets/rock.stl}}\n";
  LoadOptions options;
  options.check_supported = false;
  const LoadResult r = LoadScene(scene.string(), options);
  ASSERT_TRUE(r.model) << r.diagnostics.Format();
  EXPECT_EQ(fs::path(r.model->bodies[0].shape.mesh.file),
            (dir_ / "assets" / "rock.stl").lexically_normal());
  EXPECT_EQ(r.model->name, "rocks");  // default: the file name without extension
  EXPECT_EQ(r.model->file, scene.string());

  // The same scene read from the current folder cannot find the mesh.
  std::ofstream(scene) << kHeader
                       << "bodies:\n"
                          "  - name: rock\n"
                          "    type: static\n"
                          "    shape: {mesh: {file: assets/nothere.obj}}\n";
  const LoadResult missing = LoadScene(scene.string(), options);
  ASSERT_EQ(missing.diagnostics.Total(), 1) << missing.diagnostics.Format();
  const Diagnostic& d = missing.diagnostics.Items()[0];
  EXPECT_EQ(d.loc.file, scene.string());
  EXPECT_EQ(d.loc.line, 6);
  EXPECT_EQ(d.loc.col, 26);
  EXPECT_EQ(d.message, "body 'rock': shape.mesh.file names a file that does not exist: "
                       "'assets/nothere.obj' (looked for " +
                           (dir_ / "assets" / "nothere.obj").lexically_normal().string() + ")");
}

TEST_F(scene_files, MissingFile) {
  const std::string path = (dir_ / "nope.yaml").string();
  const LoadResult r = LoadScene(path);
  EXPECT_FALSE(r.model);
  ASSERT_EQ(r.diagnostics.Total(), 1);
  EXPECT_EQ(r.diagnostics.Items()[0].loc.line, 0);
  EXPECT_EQ(r.diagnostics.Format(), path + ": error: cannot read the scene file: no such file\n");
}

TEST_F(scene_files, EmptyFile) {
  for (const char* content : {"", "\n\n", "# just a comment\n"}) {
    const fs::path path = dir_ / "empty.yaml";
    std::ofstream(path) << content;
    const LoadResult r = LoadScene(path.string());
    EXPECT_FALSE(r.model);
    ASSERT_EQ(r.diagnostics.Total(), 1);
    EXPECT_EQ(r.diagnostics.Format(),
              path.string() +
                  ":1:1: error: the scene file is empty (it needs at least guidesim: 1 and "
                  "duration)\n");
  }
}

// ---- mistakes: one per test, with message and position -----------------------------------

TEST(scene_errors, UnknownKey) {
  ExpectOneError(std::string(kHeader) + "wind: 3\n", 3, 1, "unknown key 'wind'");
}

TEST(scene_errors, MisspeltKeySuggestsTheRightOne) {
  ExpectOneError(OneBody("    shape: {sphere: {radus: 1}}\n"), 5, 22,
                 "body 'ball': unknown key 'shape.sphere.radus' (did you mean 'radius'?)");
  ExpectOneError("guidesim: 1\ndurration: 2\n", 2, 1,
                 "unknown key 'durration' (did you mean 'duration'?)");
}

TEST(scene_errors, StringWhereANumberIsNeeded) {
  ExpectOneError("guidesim: 1\nduration: long\n", 2, 11, "duration must be a number (got long)");
  ExpectOneError("guidesim: 1\nduration: \"2\"\n", 2, 11, "duration must be a number (got \"2\")");
  ExpectOneError(OneBody("    shape: {sphere: {radius: [1]}}\n"), 5, 30,
                 "body 'ball': shape.sphere.radius must be a number (got a list)");
}

TEST(scene_errors, MissingRequiredKeyPointsAtTheParent) {
  ExpectOneError("guidesim: 1\nfps: 24\n", 1, 1, "missing required key 'duration'");
  ExpectOneError(OneBody("    shape: {sphere: {}}\n"), 5, 21,
                 "body 'ball': missing required key 'shape.sphere.radius'");
  ExpectOneError(OneBody("    position: [0, 1, 0]\n"), 4, 5,
                 "body 'ball': missing required key 'shape'");
  ExpectOneError(std::string(kHeader) + "bodies:\n  - shape: {sphere: {radius: 1}}\n", 4, 5,
                 "bodies[0]: missing required key 'name'");
}

TEST(scene_errors, NegativeRadius) {
  ExpectOneError(OneBody("    shape:\n      sphere:\n        radius: -1\n"), 7, 17,
                 "body 'ball': shape.sphere.radius must be > 0 (got -1)");
}

TEST(scene_errors, BoxSizeComponentMustBePositive) {
  ExpectOneError(OneBody("    shape: {box: {size: [1, 0, 1]}}\n"), 5, 29,
                 "body 'ball': shape.box.size[1] must be > 0 (got 0)");
}

TEST(scene_errors, MassAndDensityTogether) {
  ExpectOneError(OneBody("    shape: {sphere: {radius: 1}}\n    density: 10\n    mass: 2\n"), 7, 5,
                 "body 'ball': density and mass are given together; give only one");
}

TEST(scene_errors, DuplicateBodyName) {
  ExpectOneError(OneBody("    shape: {sphere: {radius: 1}}\n"
                         "  - name: ball\n"
                         "    shape: {sphere: {radius: 1}}\n"),
                 6, 11, "bodies[1]: name 'ball' is already used by another body (first at line 4)");
}

TEST(scene_errors, InvalidBodyName) {
  ExpectOneError(std::string(kHeader) +
                     "bodies:\n  - name: \"my ball\"\n    shape: {sphere: {radius: 1}}\n",
                 4, 11,
                 "bodies[0]: name must use only letters, digits, _ and - (got \"my ball\")");
}

TEST(scene_errors, UnknownMaterial) {
  ExpectOneError(std::string(kHeader) +
                     "materials:\n  blue: {color: \"#0000ff\"}\n"
                     "bodies:\n  - name: ball\n    shape: {sphere: {radius: 1}}\n"
                     "    material: bleu\n",
                 8, 15,
                 "body 'ball': material names an unknown material 'bleu' (did you mean 'blue'?)");
}

TEST(scene_errors, TwoShapeForms) {
  ExpectOneError(OneBody("    shape: {sphere: {radius: 1}, box: {size: [1, 1, 1]}}\n"), 5, 34,
                 "body 'ball': shape has more than one form ('sphere' and 'box'); give exactly "
                 "one");
}

TEST(scene_errors, NoShapeForm) {
  ExpectOneError(OneBody("    shape: {}\n"), 5, 12,
                 "body 'ball': shape must have one form: sphere, box, capsule, cylinder, plane, "
                 "mesh or compound");
}

TEST(scene_errors, BadColours) {
  const std::string pre = std::string(kHeader) + "materials:\n  red: {color: ";
  ExpectOneError(pre + "\"#12345g\"}\n", 4, 16,
                 "material 'red': color must be a colour \"#rrggbb\" or [r, g, b] (got "
                 "\"#12345g\")");
  ExpectOneError(pre + "[1, 0, 0, 1]}\n", 4, 16,
                 "material 'red': color must have 3 components [r, g, b] (got 4)");
  ExpectOneError(pre + "[1.5, 0, 0]}\n", 4, 17,
                 "material 'red': color[0] must be in [0, 1] (got 1.5)");
  ExpectOneError(std::string(kHeader) + "materials:\n  red:\n    color: #ff0000\n", 5, 5,
                 "material 'red': color must be a colour \"#rrggbb\" or [r, g, b] (got nothing; "
                 "quote it, an unquoted # starts a comment)");
}

TEST(scene_errors, NonFiniteNumbers) {
  ExpectOneError("guidesim: 1\nduration: .nan\n", 2, 11,
                 "duration must be a finite number (got .nan)");
  ExpectOneError(std::string(kHeader) + "gravity: [0, -.inf, 0]\n", 3, 14,
                 "gravity[1] must be a finite number (got -.inf)");
  ExpectOneError("guidesim: 1\nduration: 1e999\n", 2, 11,
                 "duration must be a finite number (got 1e999)");
}

TEST(scene_errors, WidthOutOfRange) {
  ExpectOneError(std::string(kHeader) + "render:\n  width: 10000\n", 4, 10,
                 "render.width must be an integer in 16..8192 (got 10000)");
  ExpectOneError(std::string(kHeader) + "render:\n  height: 720.5\n", 4, 11,
                 "render.height must be an integer (got 720.5)");
}

TEST(scene_errors, SamplesMustBe124) {
  ExpectOneError(std::string(kHeader) + "render: {samples: 3}\n", 3, 19,
                 "render.samples must be 1, 2 or 4 (got 3)");
}

TEST(scene_errors, YamlSyntaxError) {
  ExpectOneError("guidesim: 1\nduration: [1, 2\nfps: 3\n", 3, 4,
                 "syntax error: end of sequence flow not found");
  ExpectOneError("guidesim: 1\n\tduration: 2\n", 2, 1,
                 "syntax error: illegal tab when looking for indentation");
}

TEST(scene_errors, UnterminatedQuoteIsASyntaxError) {
  ExpectOneError("guidesim: 1\nname: \"bird\nduration: 2\n", 2, 7,
                 "syntax error: unterminated quoted string");
}

TEST(scene_errors, DuplicateKey) {
  ExpectOneError(OneBody("    shape: {sphere: {radius: 1}}\n    mass: 1\n    mass: 2\n"), 7, 5,
                 "body 'ball': duplicate key 'mass' (first at line 6)");
  ExpectOneError("guidesim: 1\nduration: 2\nduration: 3\n", 3, 1,
                 "duplicate key 'duration' (first at line 2)");
}

TEST(scene_errors, WrongFormatVersion) {
  ExpectOneError("guidesim: 2\nduration: 2\n", 1, 11,
                 "guidesim must be 1: this program reads scene format version 1 (got 2)");
  ExpectOneError("duration: 2\n", 1, 1, "missing required key 'guidesim'");
}

TEST(scene_errors, PlaneOnADynamicBody) {
  ExpectOneError(OneBody("    shape: {plane: {normal: [0, 1, 0]}}\n"), 5, 13,
                 "body 'ball': shape.plane is only allowed on static bodies (add type: static)");
}

TEST(scene_errors, PlaneWithAPosition) {
  ExpectOneError(OneBody("    type: static\n    shape: {plane: {}}\n    position: [0, 1, 0]\n"), 7,
                 5,
                 "body 'ball': position is not allowed on a body with a plane shape (the plane "
                 "is given in world coordinates by its normal and offset)");
}

TEST(scene_errors, ZeroPlaneNormal) {
  ExpectOneError(OneBody("    type: static\n    shape: {plane: {normal: [0, 0, 0]}}\n"), 6, 29,
                 "body 'ball': shape.plane.normal must be a non-zero vector (got [0, 0, 0])");
}

TEST(scene_errors, LookAtAndFollowTogether) {
  ExpectOneError(OneBody("    shape: {sphere: {radius: 1}}\ncamera:\n  look_at: [0, 0, 0]\n"
                         "  follow: ball\n"),
                 8, 3, "camera.look_at and camera.follow are given together; give only one");
}

TEST(scene_errors, FollowAnUnknownBody) {
  ExpectOneError(OneBody("    shape: {sphere: {radius: 1}}\ncamera: {follow: bal}\n"), 6, 18,
                 "camera.follow names an unknown body 'bal' (did you mean 'ball'?)");
}

TEST(scene_errors, CameraUpParallelToView) {
  ExpectOneError(std::string(kHeader) + "camera: {position: [0, 5, 0], look_at: [0, 0, 0]}\n", 3,
                 40,
                 "camera.look_at gives a view direction parallel to camera.up [0, 1, 0]; set "
                 "camera.up");
  ExpectOneError(std::string(kHeader) + "camera: {up: [0, 0, 0]}\n", 3, 14,
                 "camera.up must be a non-zero vector (got [0, 0, 0])");
}

TEST(scene_errors, FovOutOfRange) {
  ExpectOneError(std::string(kHeader) + "camera: {fov: 180}\n", 3, 15,
                 "camera.fov must be in (0, 180) (got 180)");
}

TEST(scene_errors, JointNamingAnUnknownBody) {
  ExpectOneError(OneBody("    shape: {sphere: {radius: 1}}\njoints:\n"
                         "  - {type: fixed, bodies: [ball, wing]}\n"),
                 7, 34, "joints[0]: bodies[1] names an unknown body 'wing'");
}

TEST(scene_errors, JointSameBodyTwiceAndMissingAxis) {
  const LoadResult r = Load(OneBody("    shape: {sphere: {radius: 1}}\njoints:\n"
                                    "  - {type: hinge, bodies: [ball, ball], anchor: [0, 0, 0]}\n"));
  ASSERT_EQ(r.diagnostics.Total(), 2) << r.diagnostics.Format();
  EXPECT_EQ(r.diagnostics.Items()[0].message, "joints[0]: missing required key 'axis'");
  EXPECT_EQ(r.diagnostics.Items()[0].loc.col, 5);
  EXPECT_EQ(r.diagnostics.Items()[1].message,
            "joints[0]: bodies must name two different bodies (got 'ball' twice)");
  EXPECT_EQ(r.diagnostics.Items()[1].loc.col, 27);
}

TEST(scene_errors, JointKeyOfAnotherType) {
  ExpectOneError(OneBody("    shape: {sphere: {radius: 1}}\n  - {name: b, shape: {sphere: {radius: "
                         "1}}}\njoints:\n  - {type: ball, bodies: [ball, b], anchor: [0, 0, 0], "
                         "limits: [-1, 1]}\n"),
                 8, 56, "joints[0]: key 'limits' is only used by hinge joints (this one is ball)");
}

TEST(scene_errors, HingeLimitsOutOfOrder) {
  ExpectOneError(OneBody("    shape: {sphere: {radius: 1}}\n  - {name: b, shape: {sphere: {radius: "
                         "1}}}\njoints:\n  - {type: hinge, bodies: [ball, b], anchor: [0, 0, 0], "
                         "axis: [1, 0, 0], limits: [50, -50]}\n"),
                 8, 82, "joints[0]: limits must have lo <= hi (got [50, -50])");
}

TEST(scene_errors, ActuatorWithOneKey) {
  ExpectOneError(OneBody("    shape: {sphere: {radius: 1}}\n"
                         "    actuators:\n"
                         "      translation: {max_force: 10, basic_distance: 0.5, keys: [[0, 0, "
                         "0]]}\n"),
                 7, 63, "body 'ball': actuators.translation.keys must have at least 2 points (got 1)");
}

TEST(scene_errors, ActuatorMissingRequiredKeys) {
  const LoadResult r = Load(OneBody("    shape: {sphere: {radius: 1}}\n"
                                    "    actuators:\n"
                                    "      rotation:\n"
                                    "        alpha: 1.5\n"
                                    "        keys: [{axis: [1, 0, 0], angle: 0}, {quaternion: [1, 0, 0, 0]}]\n"));
  ASSERT_EQ(r.diagnostics.Total(), 3) << r.diagnostics.Format();
  EXPECT_EQ(r.diagnostics.Items()[0].message,
            "body 'ball': missing required key 'actuators.rotation.max_torque'");
  EXPECT_EQ(r.diagnostics.Items()[1].message,
            "body 'ball': missing required key 'actuators.rotation.basic_angle'");
  EXPECT_EQ(r.diagnostics.Items()[0].loc.line, 8);
  EXPECT_EQ(r.diagnostics.Items()[0].loc.col, 9);
  EXPECT_EQ(r.diagnostics.Items()[2].message,
            "body 'ball': actuators.rotation.alpha must be in (0, 1] (got 1.5)");
}

TEST(scene_errors, RelativeToItself) {
  ExpectOneError(OneBody("    shape: {sphere: {radius: 1}}\n"
                         "    actuators:\n"
                         "      rotation: {max_torque: 1, basic_angle: 5, relative_to: ball,\n"
                         "                 keys: [{axis: [1, 0, 0], angle: 0}, {axis: [1, 0, 0], angle: 9}]}\n"),
                 7, 62,
                 "body 'ball': actuators.rotation.relative_to must name another body, not the "
                 "body itself (got ball)");
}

TEST(scene_errors, RestitutionAboveOne) {
  ExpectOneError(OneBody("    shape: {sphere: {radius: 1}}\n    restitution: 1.2\n"), 6, 18,
                 "body 'ball': restitution must be in [0, 1] (got 1.2)");
}

TEST(scene_errors, StaticBodyRefusesMotionKeys) {
  const LoadResult r = Load(OneBody("    type: static\n"
                                    "    shape: {sphere: {radius: 1}}\n"
                                    "    mass: 3\n"
                                    "    velocity: [1, 0, 0]\n"
                                    "    actuators: {}\n"));
  ASSERT_EQ(r.diagnostics.Total(), 3) << r.diagnostics.Format();
  EXPECT_EQ(r.diagnostics.Items()[0].message,
            "body 'ball': mass is not allowed on a static body (static bodies never move)");
  EXPECT_EQ(r.diagnostics.Items()[0].loc.line, 7);
  EXPECT_EQ(r.diagnostics.Items()[1].message,
            "body 'ball': velocity is not allowed on a static body (static bodies never move)");
  EXPECT_EQ(r.diagnostics.Items()[2].message,
            "body 'ball': actuators are only allowed on dynamic bodies (this body is static)");
  EXPECT_EQ(r.diagnostics.Items()[2].loc.line, 9);
}

TEST(scene_errors, BooleansMustBeYamlBooleans) {
  ExpectOneError(std::string(kHeader) + "render: {shadows: yes}\n", 3, 19,
                 "render.shadows must be true or false (got yes)");
}

TEST(scene_errors, UnknownOverlayAndLightType) {
  ExpectOneError(std::string(kHeader) + "render: {overlay: [paths, arrows]}\n", 3, 27,
                 "render.overlay[1] must be paths, targets, trails, forces or contacts (got "
                 "arrows)");
  ExpectOneError(std::string(kHeader) + "lights:\n  - {type: spot}\n", 4, 12,
                 "lights[0]: type must be ambient, directional or point (got spot)");
  ExpectOneError(std::string(kHeader) + "lights:\n  - {type: ambient, direction: [0, 1, 0]}\n",
                 4, 21, "lights[0]: key 'direction' is not used by ambient lights");
}

TEST(scene_errors, RotationForms) {
  ExpectOneError(OneBody("    shape: {sphere: {radius: 1}}\n    rotation: {axis: [0, 1, 0]}\n"), 6,
                 15, "body 'ball': missing required key 'rotation.angle'");
  ExpectOneError(OneBody("    shape: {sphere: {radius: 1}}\n"
                         "    rotation: {angle: 3, quaternion: [1, 0, 0, 0]}\n"),
                 6, 26,
                 "body 'ball': rotation.angle and rotation.quaternion are given together; give "
                 "only one");
  ExpectOneError(OneBody("    shape: {sphere: {radius: 1}}\n"
                         "    rotation: {quaternion: [1, 0, 0]}\n"),
                 6, 28,
                 "body 'ball': rotation.quaternion must be a list of 4 numbers [w, x, y, z] (got a "
                 "list of 3)");
}

TEST(scene_errors, VectorOfWrongLength) {
  ExpectOneError(OneBody("    shape: {sphere: {radius: 1}}\n    position: [0, 1]\n"), 6, 15,
                 "body 'ball': position must be a list of 3 numbers [x, y, z] (got a list of 2)");
}

TEST(scene_errors, MeshCollisionOnDynamicBodyAndCompoundRules) {
  const LoadResult r = Load(OneBody("    shape:\n"
                                    "      compound:\n"
                                    "        - shape: {plane: {}}\n"
                                    "        - shape: {compound: []}\n"
                                    "        - shape: {mesh: {file: x.obj, collision: mesh}}\n"));
  ASSERT_EQ(r.diagnostics.Total(), 4) << r.diagnostics.Format();
  EXPECT_EQ(r.diagnostics.Items()[0].message,
            "body 'ball': shape.compound[0].shape.plane is not allowed inside a compound");
  EXPECT_EQ(r.diagnostics.Items()[1].message,
            "body 'ball': shape.compound[1].shape.compound is not allowed inside a compound");
  EXPECT_EQ(r.diagnostics.Items()[2].message.rfind(
                "body 'ball': shape.compound[2].shape.mesh.file names a file that does not exist",
                0),
            0u);
  EXPECT_EQ(r.diagnostics.Items()[3].message,
            "body 'ball': shape.compound[2].shape.mesh.collision mesh is only allowed on static "
            "bodies (dynamic bodies use collision: hull)");
  EXPECT_EQ(r.diagnostics.Items()[3].loc.line, 9);
}

TEST(scene_errors, RootMustBeAMap) {
  ExpectOneError("- guidesim: 1\n", 1, 1,
                 "the scene must be a map of keys such as guidesim: 1 (got a list)");
}

TEST(scene_errors, SeveralMistakesAreAllReportedInFileOrder) {
  const std::string text = R"(guidesim: 1
duration: -1
render:
  samples: 3
bodies:
  - name: ball
    shape: {sphere: {radius: 0}}
    restitution: 2
  - name: box
    shape: {box: {size: [1, 1, 1]}}
    frction: 0.3
)";
  const LoadResult r = Load(text);
  EXPECT_FALSE(r.model);
  ASSERT_EQ(r.diagnostics.Total(), 5) << r.diagnostics.Format();
  EXPECT_EQ(r.diagnostics.Format(),
            "scene.yaml:2:11: error: duration must be > 0 (got -1)\n"
            "scene.yaml:4:12: error: render.samples must be 1, 2 or 4 (got 3)\n"
            "scene.yaml:7:30: error: body 'ball': shape.sphere.radius must be > 0 (got 0)\n"
            "scene.yaml:8:18: error: body 'ball': restitution must be in [0, 1] (got 2)\n"
            "scene.yaml:11:5: error: body 'box': unknown key 'frction' (did you mean 'friction'?)\n");
}

TEST(scene_errors, ManyMistakesAreCountedBeyondTheCap) {
  std::string text = "guidesim: 1\nduration: 1\nbodies:\n";
  for (int i = 0; i < 25; ++i) {
    text += "  - {name: b" + std::to_string(i) + ", shape: {sphere: {radius: -1}}}\n";
  }
  const LoadResult r = Load(text);
  EXPECT_EQ(r.diagnostics.Total(), 25);
  EXPECT_EQ(r.diagnostics.Items().size(), static_cast<size_t>(Diagnostics::kMaxErrors));
  EXPECT_EQ(r.diagnostics.Items().front().loc.line, 4);
  EXPECT_NE(r.diagnostics.Format().find("5 more error(s) not shown"), std::string::npos);
}

TEST(scene_errors, MoreThanOneDocument) {
  ExpectOneError("guidesim: 1\nduration: 1\n---\nfps: 2\n", 4, 1,
                 "the scene file must hold one YAML document (found 2, separated by ---)");
}

}  // namespace
}  // namespace guidesim

namespace guidesim {
namespace {

// `damping` (added to format v1): read on dynamic bodies, >= 0, refused on static ones.
TEST(scene_loader, DampingKey) {
  const std::string head = "guidesim: 1\nduration: 1\nbodies:\n";
  LoadOptions options;
  LoadResult ok = LoadSceneFromString(
      head + "  - name: a\n    shape: {sphere: {radius: 1}}\n    damping: 0.5\n", "scene.yaml", ".",
      options);
  ASSERT_TRUE(ok.model) << ok.diagnostics.Format();
  EXPECT_DOUBLE_EQ(ok.model->bodies[0].damping, 0.5);
  LoadResult neg = LoadSceneFromString(
      head + "  - name: a\n    shape: {sphere: {radius: 1}}\n    damping: -1\n", "scene.yaml", ".",
      options);
  EXPECT_FALSE(neg.model);
  EXPECT_NE(neg.diagnostics.Format().find("scene.yaml:6:14: error: body 'a': damping"),
            std::string::npos)
      << neg.diagnostics.Format();
  LoadResult st = LoadSceneFromString(head +
                                          "  - name: a\n    type: static\n    shape: {sphere: "
                                          "{radius: 1}}\n    damping: 0.5\n",
                                      "scene.yaml", ".", options);
  EXPECT_FALSE(st.model);
  EXPECT_NE(st.diagnostics.Format().find("damping"), std::string::npos);
}

}  // namespace
}  // namespace guidesim
