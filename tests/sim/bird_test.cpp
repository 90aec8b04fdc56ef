// The bird (the paper, section 5.1 and Figure 3; scenes/bird/): a body and two wings on
// hinges, guided along its path; its flight undisturbed and hit by a ball.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "scene/loader.h"
#include "sim/world.h"

namespace guidesim {
namespace {

constexpr double kPi = 3.14159265358979323846;

Model LoadBird(const std::string& variation) {
  LoadResult r = LoadScene(std::string(GUIDESIM_SOURCE_DIR) + "/scenes/bird/" + variation + ".yaml");
  EXPECT_TRUE(r.model) << r.diagnostics.Format();
  return r.model ? *r.model : Model{};
}

// What one run of a variation measured, step by step.
struct Flight {
  double arrival = -1;          // first time the target is at the last key and the body within 0.1 m of it (s)
  double final_u = 0;           // target_u at the end
  double final_dist = 1e9;      // body origin to the last key at the end (m)
  double peak_path_dist = 0;    // m
  double max_separation = 0;    // over every step and both hinges (m)
  double min_angle[2] = {1e9, 1e9}, max_angle[2] = {-1e9, -1e9};  // hinge angles (degrees)
  int swings[2] = {0, 0};       // passages from below -25 degrees to above +25 or back
};

Flight Fly(const Model& m) {
  Flight f;
  World w(m);
  const int body = m.FindBody("body");
  EXPECT_GE(body, 0);
  EXPECT_EQ(m.joints.size(), 2u);
  if (body < 0 || m.joints.size() != 2) return f;
  const size_t b = static_cast<size_t>(body);
  const Vec3 last = m.bodies[b].translation->keys.back();
  const double last_u = static_cast<double>(m.bodies[b].translation->keys.size() - 1);
  int side[2] = {0, 0};
  const int steps = static_cast<int>(std::ceil(m.duration / m.timestep - 1e-9));
  for (int s = 0; s < steps; ++s) {
    w.Step();
    const GuidanceState& g = w.state().guidance[b];
    const double d = (w.OriginPosition(b) - last).norm();
    if (f.arrival < 0 && g.target_u >= last_u - 1e-9 && d < 0.1) f.arrival = w.state().time;
    f.peak_path_dist = std::max(f.peak_path_dist, g.path_dist);
    for (size_t j = 0; j < 2; ++j) {
      f.max_separation = std::max(f.max_separation, w.JointAnchorSeparation(j));
      const double a = w.JointHingeAngle(j) * 180 / kPi;
      f.min_angle[j] = std::min(f.min_angle[j], a);
      f.max_angle[j] = std::max(f.max_angle[j], a);
      const int now = a > 25 ? 1 : (a < -25 ? -1 : 0);
      if (now != 0 && now != side[j]) {
        if (side[j] != 0) ++f.swings[j];
        side[j] = now;
      }
    }
  }
  f.final_u = w.state().guidance[b].target_u;
  f.final_dist = (w.OriginPosition(b) - last).norm();
  return f;
}

// The undisturbed bird flies its whole path and is there with time to spare.
TEST(bird, CalmBirdReachesTheEndOfItsPath) {
  const Model m = LoadBird("calm");
  ASSERT_FALSE(m.bodies.empty());
  const Flight f = Fly(m);
  std::printf("calm: arrival %.2f s of %.2f, ends %.4f m from the last key, target_u %.3f\n",
              f.arrival, m.duration, f.final_dist, f.final_u);
  const int body = m.FindBody("body");
  ASSERT_GE(body, 0);
  EXPECT_DOUBLE_EQ(f.final_u,
                   static_cast<double>(m.bodies[static_cast<size_t>(body)].translation->keys.size() - 1));
  EXPECT_LT(f.final_dist, 0.05);
  ASSERT_GT(f.arrival, 0) << "never got within 0.1 m of its last key";
  EXPECT_LT(f.arrival, m.duration - 1.0) << "less than a second to spare";
}

// The hinges hold: the anchors of body and wing stay together through the whole flight.
TEST(bird, HingesHoldThroughTheCalmFlight) {
  const Model m = LoadBird("calm");
  ASSERT_FALSE(m.bodies.empty());
  const Flight f = Fly(m);
  std::printf("calm: max anchor separation %.6f m\n", f.max_separation);
  EXPECT_LT(f.max_separation, 1e-3);
}

// The wings flap: each hinge swings over most of its [-50, 50] degree range, again and again,
// and never far past its limits.
TEST(bird, WingsFlap) {
  const Model m = LoadBird("calm");
  ASSERT_FALSE(m.bodies.empty());
  const Flight f = Fly(m);
  for (int j = 0; j < 2; ++j) {
    std::printf("hinge %d: angle %.1f .. %.1f degrees, %d swings\n", j, f.min_angle[j],
                f.max_angle[j], f.swings[j]);
    EXPECT_LT(f.min_angle[j], -35) << j;
    EXPECT_GT(f.max_angle[j], 35) << j;
    EXPECT_GT(f.min_angle[j], -53) << j << ": past its lower limit";
    EXPECT_LT(f.max_angle[j], 53) << j << ": past its upper limit";
    EXPECT_GE(f.swings[j], 20) << j;  // about 20 flaps (40 swings) in 8 s
  }
}

// A ball thrown at the bird knocks it off its path (its peak distance to the path grows) and
// it arrives later than the undisturbed bird, but it still arrives.
TEST(bird, BallKnocksTheBirdOffAndDelaysIt) {
  const Model calm = LoadBird("calm");
  const Model hit = LoadBird("one_ball");
  ASSERT_FALSE(calm.bodies.empty());
  ASSERT_FALSE(hit.bodies.empty());
  const Flight a = Fly(calm);
  const Flight b = Fly(hit);
  std::printf("calm: arrival %.2f s, peak path_dist %.3f m; one_ball: arrival %.2f s, peak "
              "path_dist %.3f m\n", a.arrival, a.peak_path_dist, b.arrival, b.peak_path_dist);
  EXPECT_GT(b.peak_path_dist, a.peak_path_dist + 0.1);
  ASSERT_GT(a.arrival, 0);
  ASSERT_GT(b.arrival, 0) << "the knocked bird never arrived";
  EXPECT_GT(b.arrival, a.arrival + 0.04);
  EXPECT_LT(b.max_separation, 0.01) << "a hinge came apart in the collision";
}

}  // namespace
}  // namespace guidesim
