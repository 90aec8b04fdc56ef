// `simulate --contacts-csv` (issue 11, docs/telemetry.md) and the warning of a deformable
// impact too stiff for the timestep, as a user runs them.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "run_guidesim.h"

namespace guidesim {
namespace {

using test::CmdResult;
using test::Guidesim;
using test::Scratch;
using test::Slurp;

const char* const kHeader =
    "time,body_a,body_b,kind,fn,fx,fy,fz,tx,ty,tz,depth_a,depth_b,area,cop_x,cop_y,cop_z,nx,ny,"
    "nz,substeps";

// A deformable ball (R 0.2, 0.5 kg) resting on the floor next to a rigid box.
const char* const kScene = R"(guidesim: 1
duration: 1
bodies:
  - {name: floor, type: static, shape: {plane: {}}}
  - name: ball
    shape: {sphere: {radius: 0.2}}
    mass: 0.5
    position: [0, 0.2, 0]
    deformable: {thickness: 0.1, stiffness: 1.0e6, damping: 5}
  - name: box
    shape: {box: {size: [0.2, 0.2, 0.2]}}
    position: [1, 0.1, 0]
)";

std::vector<std::vector<std::string>> Rows(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream l(line);
    while (std::getline(l, cell, ',')) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

TEST(ContactsCli, OneRowPerPairInContactWithTheFlesh) {
  const auto dir = Scratch("contacts_csv");
  const auto scene = dir / "scene.yaml";
  std::ofstream(scene) << kScene;
  const auto csv = dir / "contacts.csv";
  const CmdResult r = Guidesim("simulate " + scene.string() + " --contacts-csv " + csv.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const auto rows = Rows(Slurp(csv));
  ASSERT_GT(rows.size(), 2u);
  std::string header;
  for (size_t i = 0; i < rows[0].size(); ++i) header += (i ? "," : "") + rows[0][i];
  EXPECT_EQ(header, kHeader);
  int deformable = 0, rigid = 0;
  for (size_t i = 1; i < rows.size(); ++i) {
    ASSERT_EQ(rows[i].size(), 21u) << "row " << i;
    EXPECT_EQ(rows[i][1], "floor");
    if (rows[i][2] == "ball") {
      EXPECT_EQ(rows[i][3], "deformable");
      ++deformable;
      // At rest: the ball's weight on the floor, pressing it down (the normal into the floor).
      const double fn = std::stod(rows[i][4]), fy = std::stod(rows[i][6]);
      const double ny = std::stod(rows[i][18]);
      if (i + 3 > rows.size()) {
        EXPECT_NEAR(fy, -0.5 * 9.81, 0.05);
        EXPECT_NEAR(fn, 0.5 * 9.81, 0.05);
        EXPECT_DOUBLE_EQ(ny, -1);
        EXPECT_GT(std::stod(rows[i][12]), 0.002);  // the ball's compression, ~2.8 mm
        EXPECT_EQ(std::stod(rows[i][11]), 0);      // the rigid floor's
        EXPECT_GT(std::stod(rows[i][13]), 0);      // a contact area
      }
    } else {
      EXPECT_EQ(rows[i][2], "box");
      EXPECT_EQ(rows[i][3], "rigid");
      EXPECT_EQ(std::stod(rows[i][13]), 0);
      ++rigid;
    }
    EXPECT_EQ(rows[i][20], "10");
  }
  EXPECT_GT(deformable, 40);
  EXPECT_GT(rigid, 40);
}

TEST(ContactsCli, RefusedWithResumeOrOnTheTelemetryFile) {
  const auto dir = Scratch("contacts_csv_usage");
  const auto scene = dir / "scene.yaml";
  std::ofstream(scene) << kScene;
  const CmdResult same = Guidesim("simulate " + scene.string() + " --csv " + (dir / "a.csv").string() +
                                  " --contacts-csv " + (dir / "a.csv").string());
  EXPECT_EQ(same.status, 2);
  EXPECT_NE(same.err.find("--csv and --contacts-csv name one file"), std::string::npos)
      << same.err;
  const CmdResult resume = Guidesim("simulate " + scene.string() + " --cache " +
                                    (dir / "c.gsc").string() + " --resume --contacts-csv " +
                                    (dir / "b.csv").string());
  EXPECT_EQ(resume.status, 2);
  EXPECT_NE(resume.err.find("--contacts-csv cannot go with --resume"), std::string::npos)
      << resume.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "a.csv"));
  EXPECT_FALSE(std::filesystem::exists(dir / "b.csv"));
}

// k = 1e12 N/m^3 at 13.7 m/s would need far more than 256 substeps: a warning, and a bounce.
TEST(ContactsCli, TooStiffAnImpactIsSoftenedWithAWarning) {
  const auto dir = Scratch("contacts_stiff");
  const auto scene = dir / "scene.yaml";
  std::ofstream(scene) << R"(guidesim: 1
duration: 2
bodies:
  - {name: floor, type: static, shape: {plane: {}}}
  - name: ball
    shape: {sphere: {radius: 0.2}}
    mass: 1
    position: [0, 10, 0]
    deformable: {thickness: 0.05, stiffness: 1.0e12}
)";
  const CmdResult r = Guidesim("simulate " + scene.string());
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("guidesim simulate: warning: 1 timesteps needed more than 256 substeps "
                       "for a deformable impact: for those, the flesh in contact was made softer"),
            std::string::npos)
      << r.err;
}

}  // namespace
}  // namespace guidesim
