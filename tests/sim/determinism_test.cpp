// The committed determinism hash (as Box2D and Jolt keep one): the bird hit by balls and the
// knockdown are run whole, and a hash of every state (the serialized State after each
// timestep, sim/state_io.h) is compared with the value in tests/golden/determinism.txt. A
// change that moves the physics, by a bit anywhere, must update that file on purpose.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "core/hash.h"
#include "scene/loader.h"
#include "sim/state_io.h"
#include "sim/world.h"

namespace guidesim {
namespace {

const char* const kGolden = GUIDESIM_SOURCE_DIR "/tests/golden/determinism.txt";

// "name hash" lines; '#' starts a comment.
std::map<std::string, std::string> ReadGolden() {
  std::map<std::string, std::string> out;
  std::ifstream in(kGolden);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream words(line);
    std::string name, hash;
    if (words >> name >> hash) out[name] = hash;
  }
  return out;
}

std::string RunHash(const std::string& scene, std::int64_t* steps) {
  LoadResult r = LoadScene(std::string(GUIDESIM_SOURCE_DIR) + "/scenes/" + scene + ".yaml");
  EXPECT_TRUE(r.model) << r.diagnostics.Format();
  if (!r.model) return {};
  World w(*r.model);
  std::string bytes = EncodeState(w.state());
  std::uint64_t h = Fnv1a64(bytes.data(), bytes.size());
  for (std::int64_t k = 0; k < r.model->StepCount(); ++k) {
    w.Step();
    EXPECT_FALSE(w.failed()) << w.failure();
    bytes.clear();
    EncodeState(w.state(), &bytes);
    h = Fnv1a64(bytes.data(), bytes.size(), h);
  }
  *steps = w.state().step;
  return HashHex(h);
}

void ExpectHash(const std::string& name, const std::string& scene) {
  const std::map<std::string, std::string> golden = ReadGolden();
  std::int64_t steps = 0;
  const std::string got = RunHash(scene, &steps);
  ASSERT_TRUE(golden.count(name)) << kGolden << " has no line for '" << name << "'";
  EXPECT_EQ(got, golden.at(name))
      << "the states of " << scene << " (" << steps << " steps) hash differently: the physics "
      << "moved. If it was meant to, put '" << name << " " << got << "' in " << kGolden;
}

TEST(Determinism, BirdHitByBalls) { ExpectHash("bird_balls", "bird/balls"); }
TEST(Determinism, Knockdown) { ExpectHash("knockdown", "knockdown"); }
// Deformable bodies: the pressure quadrature, the adaptive substeps.
TEST(Determinism, Squash) { ExpectHash("squash", "examples/squash"); }

// The hash sees the smallest change: one bit of one position at t = 0.
TEST(Determinism, OneBitMovesTheHash) {
  LoadResult r = LoadScene(std::string(GUIDESIM_SOURCE_DIR) + "/scenes/knockdown.yaml");
  ASSERT_TRUE(r.model);
  World a(*r.model);
  State s = a.state();
  bool changed = false;
  for (size_t i = 0; i < s.bodies.size() && !changed; ++i) {
    if (r.model->bodies[i].is_static || !s.bodies[i].active) continue;
    s.bodies[i].x.y() = std::nextafter(s.bodies[i].x.y(), 1e300);
    changed = true;
  }
  ASSERT_TRUE(changed);
  World b(*r.model, s);
  for (int k = 0; k < 50; ++k) {
    a.Step();
    b.Step();
  }
  EXPECT_NE(EncodeState(a.state()), EncodeState(b.state()));
}

}  // namespace
}  // namespace guidesim
