// The implicit deformable bodies in the World's step (issue 11), against the closed forms of
// shared/research/implicit-model.md, section 1 (a ball of outer radius R, flesh T, stiffness
// k, on a rigid plane, at compression d < T):
//   force F = pi k d^2 (R - 2d/3), energy U = pi k (R d^3/3 - d^4/6)
//   Hunt-Crossley restitution e(beta v0) (the note's table), 1 - e ~ (2/3) beta v0
//   contact time t_c = 2.8044 d_max / v0, d_max = (3 m v0^2 / (2 pi k R))^(1/3)
//   rolling without slip at the radius R - d
// and the stability bound: the substeps of an impact are raised so that omega h <= 0.5, so
// restitution and resting compression do not depend on the timestep.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <utility>
#include <vector>

#include "control/actuator.h"
#include "deform/field.h"
#include "math/pose.h"
#include "snapshot/snapshot.h"
#include "sim/builders.h"
#include "sim/run.h"
#include "sim/world.h"

namespace guidesim {
namespace {

using test::Advance;

constexpr double kR = 0.2, kT = 0.1, kMass = 0.5;

Body SoftBall(const std::string& name, const Vec3& at, double k, double beta, double R = kR,
              double T = kT) {
  Body b = test::SphereBody(name, R, at);
  b.mass = kMass;
  Deformable d;
  d.thickness = T;
  d.stiffness = k;
  d.damping = beta;
  b.deformable = d;
  return b;
}

// A ball over the ground, no gravity, moving down at v0 from just above contact.
Model Approach(double k, double beta, double v0) {
  Model m = test::EmptyModel(1);
  m.gravity = Vec3::Zero();
  m.bodies.push_back(test::Ground());
  Body b = SoftBall("ball", Vec3(0, kR + 0.01, 0), k, beta);
  b.velocity = Vec3(0, -v0, 0);
  m.bodies.push_back(b);
  return m;
}

struct Bounce {
  double v_in = 0, v_out = 0;    // speeds before and after the contact (m/s)
  double t_in = -1, t_out = -1;  // when the rest surface reached and left the plane (s)
  int max_substeps = 0;
};

// Runs until the ball has come back up past its starting height's contact line.
Bounce Collide(const Model& m) {
  World w(m);
  Bounce b;
  b.v_in = -m.bodies[1].velocity.y();
  for (int s = 0; s < 2000 && b.t_out < 0; ++s) {
    w.Step([&](const std::vector<BodyState>& before, double t0, const State& after) {
      const double y0 = before[1].x.y(), y1 = after.bodies[1].x.y();
      const double t = t0 + (after.time - t0) * (y0 - kR) / (y0 - y1);
      if (b.t_in < 0 && y0 >= kR && y1 < kR) b.t_in = t;
      if (b.t_in >= 0 && b.t_out < 0 && y0 < kR && y1 >= kR) {
        b.t_out = t;
        b.v_out = after.bodies[1].v.y();
      }
    });
    b.max_substeps = std::max(b.max_substeps, w.substeps());
  }
  return b;
}

// The static compression: pi k d^2 (R - 2d/3) = m g, by Newton from the small-d law.
double RestCompression(double k, double weight) {
  double d = std::sqrt(weight / (kPi * k * kR));
  for (int i = 0; i < 50; ++i) {
    d -= (deform::SpherePlaneForce(k, kR, d) - weight) / deform::SpherePlaneStiffness(k, kR, d);
  }
  return d;
}

TEST(Deformable, RestsAtTheStaticCompression) {
  for (const double k : {1e5, 1e6, 1e7}) {
    Model m = test::EmptyModel(3);
    m.bodies.push_back(test::Ground());
    const double d = RestCompression(k, kMass * 9.81);
    m.bodies.push_back(SoftBall("ball", Vec3(0, kR - d + 0.002, 0), k, /*beta=*/5));
    World w(m);
    Advance(w, 3);
    const double sunk = kR - w.state().bodies[1].x.y();
    std::printf("k %g: rests at d = %.6g m, closed form %.6g m (%+.2e of d)\n", k, sunk, d,
                sunk / d - 1);
    EXPECT_NEAR(sunk, d, 0.005 * d) << "k " << k;
    EXPECT_NEAR(w.state().bodies[1].v.norm(), 0, 1e-4) << "k " << k;
  }
}

// The frame's surface (the snapshot stage's per-frame mesh): a ball at rest shows a flat patch
// of the analytic radius a = sqrt(2 R d - d^2), d its compression, and a bulge around it.
TEST(Deformable, RestingBallShowsItsPatchAndBulge) {
  const double k = 1e5;
  Model m = test::EmptyModel(3);
  m.bodies.push_back(test::Ground());
  const double d0 = RestCompression(k, kMass * 9.81);
  m.bodies.push_back(SoftBall("ball", Vec3(0, kR - d0, 0), k, /*beta=*/5));
  World w(m);
  Advance(w, 2);
  std::vector<BodyPose> poses(2);
  for (size_t i = 0; i < 2; ++i) {
    poses[i].position = w.OriginPosition(i);
    poses[i].rotation = w.state().bodies[i].q;
  }
  std::vector<BodyMesh> meshes;
  w.FleshMeshes(poses, &meshes);
  ASSERT_EQ(meshes.size(), 1u);
  ASSERT_EQ(meshes[0].body, 1);
  const TriMesh& rest = w.compiled().flesh[1]->display.rest;
  const TriMesh& mesh = meshes[0].mesh;
  ASSERT_EQ(mesh.vertices.size(), rest.vertices.size());
  const Vec3 centre = w.state().bodies[1].x;
  const double d = kR - centre.y();
  ASSERT_NEAR(d, d0, 0.005 * d0);
  const Mat3 R = w.state().bodies[1].q.toRotationMatrix();
  double patch = 0, edge = 0, bulge = 0;
  for (size_t v = 0; v < mesh.vertices.size(); ++v) {
    const Vec3 p = centre + R * mesh.vertices[v];
    EXPECT_GT(p.y(), -1e-9) << "vertex " << v << " is below the floor";
    if (std::abs(p.y()) < 1e-9) patch = std::max(patch, std::hypot(p.x(), p.z()));
    bulge = std::max(bulge, (mesh.vertices[v] - rest.vertices[v]).norm() *
                                (mesh.vertices[v].norm() > rest.vertices[v].norm() ? 1 : 0));
  }
  for (const auto& t : rest.triangles) {
    for (int c = 0; c < 3; ++c) {
      edge = std::max(edge, (rest.vertices[t[c]] - rest.vertices[t[(c + 1) % 3]]).norm());
    }
  }
  const double a = deform::SpherePlaneContactRadius(kR, d);
  std::printf("resting ball: patch radius %.5f m, analytic %.5f m (edge %.4f m); bulge %.2f d\n",
              patch, a, edge, bulge / d);
  EXPECT_LE(patch, a + 1e-9);
  EXPECT_GT(patch, a - edge);
  EXPECT_GT(bulge, 0.1 * d) << "no visible bulge";  // M ~ 0.41 d at the default ratio
  EXPECT_LT(bulge, 0.7 * d);
}

// No damping: the flesh gives back all it took, bounce after bounce (apex heights to 1%).
TEST(Deformable, ElasticDropConservesEnergyOverFifteenBounces) {
  Model m = test::EmptyModel(20);
  m.bodies.push_back(test::Ground());
  const double h0 = 1.0;
  m.bodies.push_back(SoftBall("ball", Vec3(0, kR + h0, 0), 1e6, 0));
  World w(m);
  std::vector<double> apex;
  double prev_vy = 0;
  for (int s = 0; s < 1500 && apex.size() < 15; ++s) {
    w.Step();
    const double vy = w.state().bodies[1].v.y();
    if (prev_vy > 0 && vy <= 0) apex.push_back(w.state().bodies[1].x.y() - kR);
    prev_vy = vy;
  }
  ASSERT_EQ(apex.size(), 15u);
  double worst = 0;
  for (const double a : apex) worst = std::max(worst, std::abs(a / h0 - 1));
  std::printf("15 elastic bounces from %.3g m: apex heights within %.2e of it\n", h0, worst);
  // The apex of a timestep is within v dt of the true one: g dt^2 / 2 of height.
  for (size_t i = 0; i < apex.size(); ++i) EXPECT_NEAR(apex[i], h0, 0.01 * h0) << "bounce " << i;
}

// e = 1 without damping at the default timestep (2 ms substeps) up to k = 1e8 N/m^3, where a
// fixed substep would inject energy (omega h = 2.75: e = 4.4 in the research note's table).
TEST(Deformable, ElasticRestitutionHoldsForStiffFleshThroughMoreSubsteps) {
  const double v0 = 6.26;  // a drop from 2 m
  for (const double k : {1e5, 1e6, 1e7, 1e8}) {
    const Bounce b = Collide(Approach(k, 0, v0));
    ASSERT_GT(b.t_out, 0) << "k " << k;
    std::printf("k %g, v0 %.3g m/s, no damping: e = %.5f, %d substeps at most\n", k, v0,
                b.v_out / b.v_in, b.max_substeps);
    EXPECT_NEAR(b.v_out / b.v_in, 1.0, 0.01) << "k " << k;
    if (k >= 1e8) {
      EXPECT_GT(b.max_substeps, 10) << "k " << k;
    }
  }
}

// Past what 256 substeps can follow (k = 1e12 N/m^3 at 13.7 m/s: omega h would be ~4 at the
// cap), the pair's flesh is softened for those timesteps instead of injecting energy (with
// the explicit force alone the ball left at 50 m/s): it bounces back, and the World says so.
TEST(Deformable, FleshTooStiffForTheTimestepIsSoftenedNotBlownUp) {
  const Model m = Approach(1e12, 0, 13.7);
  World w(m);
  double v_out = 0;
  for (int s = 0; s < 40; ++s) {
    w.Step();
    if (w.state().bodies[1].x.y() > kR + 0.005 && w.state().bodies[1].v.y() > 0) {
      v_out = w.state().bodies[1].v.y();
      break;
    }
  }
  EXPECT_GT(w.substeps_capped(), 0);
  EXPECT_NEAR(v_out / 13.7, 1.0, 0.02);
}

// Restitution does not depend on the timestep: the same impact at dt = 0.04 s with 4
// substeps (h = 10 ms, omega h = 2.8 at k = 1e6 without more substeps) and at dt = 0.01 s.
TEST(Deformable, RestitutionDoesNotDependOnTheTimestep) {
  for (const auto& [dt, n] : {std::pair{0.04, 4}, std::pair{0.01, 10}, std::pair{0.02, 10}}) {
    for (const double beta : {0.0, 0.25}) {
      Model m = Approach(1e6, beta, 2);
      m.timestep = dt;
      m.substeps = n;
      const Bounce b = Collide(m);
      ASSERT_GT(b.t_out, 0) << "dt " << dt;
      const double expect = beta == 0 ? 1.0 : 0.7484;  // Hunt-Crossley at beta v0 = 0.5
      EXPECT_NEAR(b.v_out / b.v_in, expect, 0.01 * expect) << "dt " << dt << ", beta " << beta;
    }
  }
}

// Hunt-Crossley: e against beta v0 from the research note's table.
TEST(Deformable, RestitutionFollowsHuntCrossley) {
  const double v0 = 2;
  const struct { double bv0, e; } table[] = {{0.1, 0.9375}, {0.3, 0.8329}, {0.5, 0.7484},
                                             {1, 0.5936}};
  for (const auto& row : table) {
    const Bounce b = Collide(Approach(1e6, row.bv0 / v0, v0));
    ASSERT_GT(b.t_out, 0);
    std::printf("beta v0 %.2g: e = %.4f, Hunt-Crossley %.4f\n", row.bv0, b.v_out / b.v_in, row.e);
    EXPECT_NEAR(b.v_out / b.v_in, row.e, 0.01 * row.e) << "beta v0 " << row.bv0;
  }
  // Small beta v0: 1 - e ~ (2/3) beta v0.
  const Bounce b = Collide(Approach(1e6, 0.02 / v0, v0));
  EXPECT_NEAR(1 - b.v_out / b.v_in, 2.0 / 3 * 0.02, 0.1 * 2.0 / 3 * 0.02);
}

// t_c = 2.8044 d_max / v0 (the small-d law; 4% from the exact law at d/R = 0.18).
TEST(Deformable, ContactTimeMatchesTheClosedForm) {
  for (const double v0 : {1.0, 3.0}) {
    const double k = 1e6;
    const double d_max = std::cbrt(3 * kMass * v0 * v0 / (2 * kPi * k * kR));
    const Bounce b = Collide(Approach(k, 0, v0));
    ASSERT_GT(b.t_out, 0);
    const double expect = 2.8044 * d_max / v0;
    std::printf("v0 %.3g m/s, d_max/R %.3f: contact time %.5f s, closed form %.5f s\n", v0,
                d_max / kR, b.t_out - b.t_in, expect);
    EXPECT_NEAR(b.t_out - b.t_in, expect, 0.04 * expect) << "v0 " << v0 << ", d/R " << d_max / kR;
  }
}

// Rolling on a flat patch: the slip is nil at the centre of pressure, R - d below the centre.
TEST(Deformable, RollsWithoutSlipAtTheCoreToFloorRadius) {
  const double k = 1e5;
  Model m = test::EmptyModel(3);
  m.bodies.push_back(test::Ground());
  const double d = RestCompression(k, kMass * 9.81);
  Body b = SoftBall("ball", Vec3(0, kR - d, 0), k, 0);
  b.velocity = Vec3(1, 0, 0);  // sliding: friction sets it rolling
  b.friction = 1;
  m.bodies.push_back(b);
  World w(m);
  Advance(w, 2);
  const BodyState& s = w.state().bodies[1];
  ASSERT_GT(std::abs(s.w.z()), 1);
  const double radius = -s.v.x() / s.w.z();
  const double h = s.x.y();  // the centre's height: the core-to-floor distance
  std::printf("rolls at radius %.6g m; R - d = %.6g m, R = %.3g m\n", radius, h, kR);
  EXPECT_NEAR(radius, h, 2e-3 * h);
  EXPECT_LT(h, kR - 0.5 * d);  // it rolls on its compressed radius, not on R
}

// Two deformable balls head on, no gravity: momentum is kept to round-off, the forces on
// the two are opposite.
TEST(Deformable, HeadOnPairKeepsMomentum) {
  Model m = test::EmptyModel(1);
  m.gravity = Vec3::Zero();
  Body a = SoftBall("a", Vec3(-0.25, 0, 0), 1e6, 0.5);
  a.velocity = Vec3(2, 0, 0);
  Body b = SoftBall("b", Vec3(0.25, 0.02, 0), 4e6, 0, 0.25, 0.12);
  b.mass = 2;
  b.velocity = Vec3(-1, 0, 0);
  m.bodies.push_back(a);
  m.bodies.push_back(b);
  World w(m);
  auto momentum = [&]() {
    return kMass * w.state().bodies[0].v + 2 * w.state().bodies[1].v;
  };
  const Vec3 p0 = momentum();
  bool touched = false;
  for (int s = 0; s < 50; ++s) {
    w.Step();
    EXPECT_LT((momentum() - p0).norm(), 1e-9 * p0.norm()) << "step " << s;
    for (const FleshPair& p : w.flesh_pairs()) {
      if (p.patch.touching) touched = true;
    }
  }
  EXPECT_TRUE(touched);
  std::printf("head-on pair: momentum kept to %.2e relative\n", (momentum() - p0).norm() / p0.norm());
  // They bounced: a now moves back.
  EXPECT_LT(w.state().bodies[0].v.x(), 0);
}

// A compression past the flesh: the cores collide as rigid bodies, nothing passes through.
TEST(Deformable, CoresCollideWhenTheFleshIsCrushed) {
  Model m = test::EmptyModel(1);
  m.bodies.push_back(test::Ground());
  Body b = SoftBall("ball", Vec3(0, kR + 0.01, 0), 1e3, 0);  // far too soft for its speed
  b.velocity = Vec3(0, -8, 0);
  m.bodies.push_back(b);
  World w(m);
  double lowest = 1;
  bool core = false;
  std::vector<World::ContactReport> reports;
  for (int s = 0; s < 40; ++s) {
    w.Step();
    lowest = std::min(lowest, w.state().bodies[1].x.y());
    w.ContactReports(&reports);
    for (const World::ContactReport& r : reports) {
      if (r.kind == World::ContactReport::Kind::kCore) core = true;
    }
  }
  EXPECT_TRUE(core);
  EXPECT_GT(lowest, kR - kT - 0.01);  // the core (radius R - T) did not sink into the ground
}

// A timestep that takes more substeps for a stiff impact recomputes the guided bodies' forces
// for the count it uses: a hovering guided ball's sensor keeps reading gravity alone.
TEST(Deformable, GuidanceUsesTheSubstepsTaken) {
  Model m = test::EmptyModel(4);
  Body g = test::SphereBody("guided", 0.1, Vec3(5, 2, 0));
  g.mass = 1;
  TranslationActuator ta;
  ta.max_force = 100;
  ta.basic_distance = 0.1;
  ta.keys = {Vec3(5, 2, 0), Vec3(5, 2.001, 0)};
  g.translation = ta;
  m.bodies.push_back(g);
  // Two stiff balls meeting in mid-air at t ~ 2.5 s.
  Body a = SoftBall("a", Vec3(-2.5 - kR, 10, 0), 1e8, 0);
  a.velocity = Vec3(1, 0, 0);
  Body b = SoftBall("b", Vec3(2.5 + kR, 10, 0), 1e8, 0);
  b.velocity = Vec3(-1, 0, 0);
  m.bodies.push_back(a);
  m.bodies.push_back(b);
  World w(m);
  Advance(w, 2.3);
  const Vec3 settled = w.state().guidance[0].external_force;
  EXPECT_NEAR(settled.y(), -9.81, 0.01);
  int raised = 0;
  for (int s = 0; s < 30; ++s) {
    w.Step();
    if (w.substeps() > m.substeps) ++raised;
    // A force computed for 10 substeps and held over 30 would read as ~0.1 g of external push.
    EXPECT_NEAR(w.state().guidance[0].external_force.y(), settled.y(), 1e-5) << "step " << s;
  }
  EXPECT_GT(raised, 0);
}

}  // namespace
}  // namespace guidesim
