// One formula for the frame and step counts (Model::FrameCount/StepCount, FramesFor/StepsFor),
// shared by the loader's limit checks: a model loaded at the limit has exactly that many
// steps, and one step more is refused with the count the same formula gives.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>

#include "scene/loader.h"
#include "scene/model.h"
#include "scene_text.h"

namespace guidesim {
namespace {

TEST(step_count, FormulasAtTheirRoundingEdges) {
  // 0.3 / 0.1 = 2.9999999999999996 and 0.7 * 30 = 20.999999999999996 in double.
  EXPECT_EQ(StepsFor(0.3, 0.1), 3.0);
  EXPECT_EQ(FramesFor(0.7, 30), 22.0);
  EXPECT_EQ(StepsFor(0.05, 0.02), 3.0);  // ceil(2.5)
  EXPECT_EQ(StepsFor(1, 0), 0.0);        // no timestep: no steps
  EXPECT_EQ(StepsFor(1, -1), 0.0);
  Model m;
  m.duration = 0.3;
  m.timestep = 0.1;
  m.fps = 30;
  EXPECT_EQ(m.StepCount(), 3);
  EXPECT_EQ(m.FrameCount(), 10);
  m.duration = 0.7;
  EXPECT_EQ(m.FrameCount(), 22);
}

TEST(step_count, LoaderCountsWithTheSameFormula) {
  const LoadResult r =
      test::LoadText("guidesim: 1\nduration: 1\ntimestep: 0.0000001\nsubsteps: 1\n");
  ASSERT_TRUE(r.model.has_value()) << r.diagnostics.Format();
  EXPECT_EQ(r.model->StepCount(), limits::kMaxTimesteps);  // exactly at the limit
  EXPECT_EQ(static_cast<double>(r.model->StepCount()), StepsFor(1, 1e-7));
  // 1.0000001 / 1e-7 = 10000001.000000002: one step past the limit.
  test::ExpectOneError("guidesim: 1\nduration: 1.0000001\ntimestep: 0.0000001\nsubsteps: 1\n", 2,
                       11,
                       "duration gives 10000001 timesteps (duration 1 s / timestep 1e-07 s); the "
                       "limit is 10000000 timesteps");
}

}  // namespace
}  // namespace guidesim
