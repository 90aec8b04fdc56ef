// The rigid-body world without contacts: closed forms of ballistic motion and the
// conservation laws of free rotation.
#include <gtest/gtest.h>

#include <cstdio>

#include "sim/frames.h"
#include "sim/world.h"

namespace guidesim {
namespace {

Model BallModel(double timestep, int substeps) {
  Model m;
  m.file = "test.yaml";
  m.name = "test";
  m.duration = 2;
  m.timestep = timestep;
  m.substeps = substeps;
  Body b;
  b.name = "ball";
  b.shape.kind = ShapeKind::kSphere;
  b.shape.radius = 0.1;
  b.position = Vec3(1, 10, -2);
  m.bodies.push_back(b);
  return m;
}

// Semi-implicit Euler with substep h under constant g gives, after n substeps (t = n h),
//   x_n = x0 + v0 t + g t^2 / 2 + g h t / 2,
// the closed form plus a first-order term. The test checks the discrete form to 1e-9
// relative (round-off only) and the continuous closed form within its bound |g| h t / 2.
void CheckBallistic(const Vec3& v0, double timestep, int substeps) {
  Model m = BallModel(timestep, substeps);
  m.bodies[0].velocity = v0;
  World world(m);
  const Vec3 x0 = m.bodies[0].position, g = m.gravity;
  const double h = timestep / substeps;
  for (int step = 1; step <= 100; ++step) {
    world.Step();
    const double t = world.state().time;
    const Vec3 closed = x0 + v0 * t + 0.5 * g * t * t;
    const Vec3 discrete = closed + 0.5 * g * h * t;
    const Vec3 x = world.OriginPosition(0);
    EXPECT_LE((x - discrete).norm(), 1e-9 * discrete.norm()) << "t=" << t;
    EXPECT_LE((x - closed).norm(), 0.5 * g.norm() * h * t * (1 + 1e-9)) << "t=" << t;
    const Vec3 v_closed = v0 + g * t;
    EXPECT_LE((world.state().bodies[0].v - v_closed).norm(), 1e-9 * v_closed.norm());
  }
  EXPECT_NEAR(world.state().time, 100 * timestep, 1e-12);
}

TEST(World, FreeFallMatchesClosedForm) { CheckBallistic(Vec3::Zero(), 0.02, 10); }
TEST(World, ProjectileMatchesClosedForm) { CheckBallistic(Vec3(3, 4, -1), 0.02, 10); }
TEST(World, ProjectileWithOneSubstep) { CheckBallistic(Vec3(-2, 7, 0.5), 0.01, 1); }

// Finer substeps converge to the closed form at first order.
TEST(World, ErrorIsFirstOrderInSubstep) {
  double errors[2];
  for (int k = 0; k < 2; ++k) {
    Model m = BallModel(0.02, k == 0 ? 5 : 10);
    World world(m);
    for (int s = 0; s < 50; ++s) world.Step();
    const double t = world.state().time;
    errors[k] = std::abs(world.OriginPosition(0).y() - (10 - 0.5 * 9.81 * t * t));
  }
  EXPECT_NEAR(errors[0] / errors[1], 2.0, 1e-6);
}

TEST(World, StaticBodiesDoNotMove) {
  Model m = BallModel(0.02, 10);
  m.bodies[0].is_static = true;
  World world(m);
  for (int s = 0; s < 10; ++s) world.Step();
  EXPECT_EQ(world.OriginPosition(0), m.bodies[0].position);
}

// An asymmetric box tumbling near its unstable middle axis (the "tennis racket" flip): the
// world angular momentum vector and the kinetic energy are conserved to 1e-4 relative over
// 10 s, with the scene's default timestep and substeps.
TEST(World, TorqueFreeTumblingConservesMomentumAndEnergy) {
  Model m;
  m.duration = 10;
  m.gravity = Vec3::Zero();
  Body b;
  b.name = "box";
  b.shape.kind = ShapeKind::kBox;
  b.shape.size = Vec3(0.2, 0.6, 1.0);
  b.rotation = Quat(Eigen::AngleAxisd(0.3, Vec3(1, 2, 3).normalized()));
  b.angular_velocity = b.rotation * Vec3(0.05, 4.0, 0.08);  // mostly about the middle axis
  m.bodies.push_back(b);
  World world(m);
  const Vec3 L0 = world.AngularMomentum(0);
  const double E0 = world.KineticEnergy(0);
  double max_dl = 0, max_de = 0;
  Vec3 w_body_min = Vec3::Constant(1e9), w_body_max = -w_body_min;
  const int steps = static_cast<int>(std::lround(10.0 / m.timestep));
  for (int s = 0; s < steps; ++s) {
    world.Step();
    max_dl = std::max(max_dl, (world.AngularMomentum(0) - L0).norm() / L0.norm());
    max_de = std::max(max_de, std::abs(world.KineticEnergy(0) - E0) / E0);
    const Vec3 wb = world.state().bodies[0].q.conjugate() * world.state().bodies[0].w;
    w_body_min = w_body_min.cwiseMin(wb);
    w_body_max = w_body_max.cwiseMax(wb);
  }
  std::printf("max relative |dL| %.3g, |dE| %.3g over 10 s\n", max_dl, max_de);
  EXPECT_LT(max_dl, 1e-4);
  EXPECT_LT(max_de, 1e-4);
  // The motion is really a tumble: the spin about the middle axis flips sign.
  EXPECT_LT(w_body_min.y(), -3.0);
  EXPECT_GT(w_body_max.y(), 3.0);
  EXPECT_NEAR(world.state().time, 10.0, 1e-9);
}

// A sphere spinning in zero gravity turns exactly by w t.
TEST(World, IsotropicBodySpinsAtConstantRate) {
  Model m = BallModel(0.02, 10);
  m.gravity = Vec3::Zero();
  m.bodies[0].angular_velocity = Vec3(0, DegToRad(90), 0);
  World world(m);
  for (int s = 0; s < 50; ++s) world.Step();  // 1 s
  const Quat expect(Eigen::AngleAxisd(DegToRad(90), Vec3::UnitY()));
  EXPECT_LT(QuatAngleBetween(world.state().bodies[0].q, expect), 1e-9);
}

// Frames: frame i shows time i / fps; poses are interpolated between substeps, so a
// free-falling body's frame position matches the discrete trajectory at that time.
TEST(Frames, FrameTimesAndInterpolation) {
  Model m = BallModel(0.02, 10);
  m.duration = 1;
  m.fps = 30;
  ASSERT_EQ(m.FrameCount(), 31);
  World world(m);
  std::vector<int> seen;
  const double h = 0.002, y0 = 10;
  RunFrames(world, 0, 30, [&](const FrameSnapshot& f) {
    const int i = static_cast<int>(f.frame);
    const std::vector<BodyPose>& poses = f.poses;
    seen.push_back(i);
    const double t = i / 30.0;
    // Discrete trajectory: y(kh) = y0 - g h^2 k (k+1) / 2; linear between substeps.
    const double k = std::floor(t / h + 1e-9);
    const double s = t / h - k;
    auto y_at = [&](double kk) { return y0 - 9.81 * h * h * kk * (kk + 1) / 2; };
    const double expect = (1 - s) * y_at(k) + s * y_at(k + 1);
    EXPECT_NEAR(poses[0].position.y(), expect, 1e-9) << "frame " << i;
    return true;
  });
  ASSERT_EQ(seen.size(), 31u);
  for (int i = 0; i < 31; ++i) EXPECT_EQ(seen[static_cast<size_t>(i)], i);
  EXPECT_GE(world.state().time, 1.0 - 1e-12);
  EXPECT_LT(world.state().time, 1.0 + m.timestep);
}

TEST(Frames, FrameRangeStillSimulatesFromZero) {
  Model m = BallModel(0.02, 10);
  World a(m), b(m);
  std::vector<BodyPose> last_a, last_b;
  RunFrames(a, 0, 20, [&](const FrameSnapshot& f) {
    if (f.frame == 20) last_a = f.poses;
    return true;
  });
  int count = 0;
  RunFrames(b, 15, 20, [&](const FrameSnapshot& f) {
    ++count;
    if (f.frame == 20) last_b = f.poses;
    return true;
  });
  EXPECT_EQ(count, 6);
  ASSERT_FALSE(last_b.empty());
  EXPECT_EQ(last_a[0].position, last_b[0].position);
}

}  // namespace
}  // namespace guidesim
