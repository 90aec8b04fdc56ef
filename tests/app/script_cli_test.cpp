// `simulate --events-csv` and `-v` (issue 14, point 6; docs/guidance.md "Scripts",
// lib/sim/telemetry.h EventsHeader), as a user runs them: the relay's transitions, one row
// each, at the times the -v lines print and the telemetry shows; the usage errors; a scene
// without scripts; no events file left by an interrupted run; a blow-up's transitions kept.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "child_process.h"
#include "run_guidesim.h"

namespace guidesim {
namespace {

namespace fs = std::filesystem;
using test::Child;
using test::CmdResult;
using test::Guidesim;
using test::HasEntryContaining;
using test::Spawn;
using test::WaitFor;
using test::kBinary;
using test::ShellQuote;
using test::Slurp;

const std::string kRelay = std::string(GUIDESIM_SOURCE_DIR) + "/scenes/sync/relay.yaml";
const char* const kHeader = "time,script,from,to,event";

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

std::vector<std::string> Cells(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.push_back("");
  return cells;
}

std::string G6(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

class ScriptCli : public test::TempDirTest {};

TEST_F(ScriptCli, RelayEventsCsvHasTheStartAndThreeTransitionsAtTheVerboseLinesTimes) {
  const std::string events = (dir_ / "events.csv").string();
  const CmdResult r = Guidesim("simulate " + ShellQuote(kRelay) + " --events-csv " +
                               ShellQuote(events) + " -q -v");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("simulated 450 steps"), std::string::npos) << r.out;
  const std::string text = Slurp(events);
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n');
  const std::vector<std::string> lines = Lines(text);
  ASSERT_EQ(lines.size(), 5u) << text;
  EXPECT_EQ(lines[0], kHeader);
  EXPECT_EQ(lines[1], "0,relay,,approach,start");
  const std::vector<std::vector<std::string>> expected = {
      {"relay", "approach", "first_leg", "contact striker runner"},
      {"relay", "first_leg", "second_leg", "key_reached runner 3"},
      {"relay", "second_leg", "finished", "path_end anchor"}};
  // The -v lines on stderr, one per row.
  std::vector<std::string> verbose;
  for (const std::string& l : Lines(r.err)) {
    if (l.rfind("guidesim simulate: t = ", 0) == 0) verbose.push_back(l);
  }
  ASSERT_EQ(verbose.size(), 4u) << r.err;
  EXPECT_EQ(verbose[0], "guidesim simulate: t = 0 s: script relay starts in approach");
  double previous = 0;
  for (size_t k = 0; k < 3; ++k) {
    const std::vector<std::string> cells = Cells(lines[k + 2]);
    ASSERT_EQ(cells.size(), 5u) << lines[k + 2];
    const double t = std::stod(cells[0]);
    EXPECT_GT(t, previous) << lines[k + 2];
    previous = t;
    // On a timestep boundary (0.02 s).
    EXPECT_NEAR(t / 0.02, std::round(t / 0.02), 1e-9) << lines[k + 2];
    for (size_t c = 0; c < 4; ++c) EXPECT_EQ(cells[c + 1], expected[k][c]) << lines[k + 2];
    EXPECT_EQ(verbose[k + 1], "guidesim simulate: t = " + G6(t) + " s: script relay: " +
                                  cells[2] + " -> " + cells[3] + " (" + cells[4] + ")");
  }
}

// The rows' times against the telemetry of the same run: the contact row is the first step
// in which the runner (at rest, disabled) moves sideways; key_reached runner 3 the first row
// whose runner target_u is >= 3; path_end anchor the first whose anchor target_u is >= 3
// (its last key).
TEST_F(ScriptCli, EventTimesAgreeWithTheTelemetryOfTheSameRun) {
  const std::string events = (dir_ / "events.csv").string(), csv = (dir_ / "t.csv").string();
  const CmdResult r = Guidesim("simulate " + ShellQuote(kRelay) + " --events-csv " +
                               ShellQuote(events) + " --csv " + ShellQuote(csv) + " -q");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::vector<std::string> rows = Lines(Slurp(csv));
  ASSERT_GT(rows.size(), 1u);
  const std::vector<std::string> head = Cells(rows[0]);
  auto column = [&](const std::string& name) {
    for (size_t c = 0; c < head.size(); ++c) {
      if (head[c] == name) return c;
    }
    ADD_FAILURE() << name;
    return size_t{0};
  };
  const size_t time = column("time"), body = column("body"), vx = column("vx"), vz = column("vz"),
               u = column("target_u");
  std::string pushed, runner3, anchor_end;
  for (size_t k = 1; k < rows.size(); ++k) {
    const std::vector<std::string> c = Cells(rows[k]);
    if (c[body] == "runner") {
      if (pushed.empty() && (std::stod(c[vx]) != 0 || std::stod(c[vz]) != 0)) pushed = c[time];
      if (runner3.empty() && std::stod(c[u]) >= 3) runner3 = c[time];
    }
    if (c[body] == "anchor" && anchor_end.empty() && std::stod(c[u]) >= 3) anchor_end = c[time];
  }
  const std::vector<std::string> lines = Lines(Slurp(events));
  ASSERT_EQ(lines.size(), 5u);
  EXPECT_EQ(Cells(lines[2])[0], pushed) << lines[2];
  EXPECT_EQ(Cells(lines[3])[0], runner3) << lines[3];
  EXPECT_EQ(Cells(lines[4])[0], anchor_end) << lines[4];
}

// Writing a cache (the frames' sampler steps the World) gives the same rows.
TEST_F(ScriptCli, WithACacheTheEventsCsvIsTheSame) {
  const std::string plain = (dir_ / "plain.csv").string(), cached = (dir_ / "cached.csv").string();
  CmdResult r = Guidesim("simulate " + ShellQuote(kRelay) + " -q --events-csv " + ShellQuote(plain));
  ASSERT_EQ(r.status, 0) << r.err;
  r = Guidesim("simulate " + ShellQuote(kRelay) + " -q --events-csv " + ShellQuote(cached) +
               " --cache " + ShellQuote((dir_ / "c.gsc").string()));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(Lines(Slurp(plain)).size(), 5u);
  EXPECT_EQ(Slurp(cached), Slurp(plain));
}

TEST_F(ScriptCli, EventsCsvWithResumeOrOnAnotherOutputsFileIsAUsageError) {
  const std::string events = (dir_ / "e.csv").string(), cache = (dir_ / "c.gsc").string();
  CmdResult r = Guidesim("simulate " + ShellQuote(kRelay) + " -q --cache " + ShellQuote(cache) +
                         " --resume --events-csv " + ShellQuote(events));
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("--events-csv cannot go with --resume"), std::string::npos) << r.err;
  r = Guidesim("simulate " + ShellQuote(kRelay) + " -q --csv " + ShellQuote(events) +
               " --events-csv " + ShellQuote(events));
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("--csv and --events-csv name one file"), std::string::npos) << r.err;
  r = Guidesim("simulate " + ShellQuote(kRelay) + " -q --contacts-csv " + ShellQuote(events) +
               " --events-csv " + ShellQuote(events));
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("--contacts-csv and --events-csv name one file"), std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(events));
  EXPECT_FALSE(fs::exists(cache));
}

TEST_F(ScriptCli, ASceneWithoutScriptsGivesTheHeaderAlone) {
  const std::string scene = Write("plain.yaml", R"(guidesim: 1
duration: 0.5
bodies:
  - {name: floor, type: static, shape: {plane: {}}}
  - {name: ball, shape: {sphere: {radius: 0.1}}, position: [0, 1, 0]}
)");
  const std::string events = (dir_ / "e.csv").string();
  const CmdResult r =
      Guidesim("simulate " + ShellQuote(scene) + " -q -v --events-csv " + ShellQuote(events));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(Slurp(events), std::string(kHeader) + "\n");
  EXPECT_EQ(r.err.find("script"), std::string::npos) << r.err;
}

// The lines a command prints for the script transitions ("guidesim CMD: t = ..."), without
// the command's prefix.
std::vector<std::string> TransitionLines(const std::string& err, const std::string& command) {
  std::vector<std::string> lines;
  const std::string prefix = "guidesim " + command + ": ";
  for (const std::string& l : Lines(err)) {
    if (l.rfind(prefix + "t = ", 0) == 0) lines.push_back(l.substr(prefix.size()));
  }
  return lines;
}

// render -v prints the transitions of the frames it simulates, as simulate -v does; from a
// cache it says the cached frames give none; with --compare it is a usage error.
TEST_F(ScriptCli, RenderVerbosePrintsTheSimulationsTransitions) {
  const CmdResult sim = Guidesim("simulate " + ShellQuote(kRelay) + " -q -v");
  ASSERT_EQ(sim.status, 0) << sim.err;
  const std::vector<std::string> expected = TransitionLines(sim.err, "simulate");
  ASSERT_EQ(expected.size(), 4u) << sim.err;
  const std::string small = " --width 32 --height 18 --samples 1 -q -v -o ";
  const CmdResult render = Guidesim("render " + ShellQuote(kRelay) + small +
                                    ShellQuote((dir_ / "frames").string()));
  ASSERT_EQ(render.status, 0) << render.err;
  EXPECT_EQ(TransitionLines(render.err, "render"), expected) << render.err;
  // From a whole cache: no transitions, and a line that says why.
  const std::string cache = (dir_ / "relay.gsc").string();
  ASSERT_EQ(Guidesim("simulate " + ShellQuote(kRelay) + " -q --cache " + ShellQuote(cache)).status, 0);
  const CmdResult cached = Guidesim("render " + ShellQuote(kRelay) + small +
                                    ShellQuote((dir_ / "cached").string()) + " --cache " +
                                    ShellQuote(cache));
  ASSERT_EQ(cached.status, 0) << cached.err;
  EXPECT_TRUE(TransitionLines(cached.err, "render").empty()) << cached.err;
  EXPECT_NE(cached.err.find("come with no script transitions (simulate -v prints them)"),
            std::string::npos)
      << cached.err;
  const CmdResult compare = Guidesim("render " + ShellQuote(kRelay) + small +
                                     ShellQuote((dir_ / "cmp").string()) + " --compare timed");
  EXPECT_EQ(compare.status, 2) << compare.err;
  EXPECT_NE(compare.err.find("-v cannot go with --compare"), std::string::npos) << compare.err;
}

// Ctrl-C: the events file is written at the end of a run only; an interrupted run leaves
// neither it nor its temporary file (as --csv).
TEST_F(ScriptCli, AnInterruptedRunLeavesNoEventsFile) {
  const std::string scene = Write("long.yaml", R"(guidesim: 1
duration: 1000
timestep: 0.001
substeps: 1
bodies:
  - {name: floor, type: static, shape: {plane: {}}}
  - {name: box, shape: {box: {size: [0.5, 0.5, 0.5]}}, position: [0, 0.25, 0]}
scripts:
  - name: s
    states:
      - name: a
        transitions: [{when: {time: 0.01}, to: b}]
      - name: b
)");
  const fs::path out = dir_ / "out";
  fs::create_directories(out);
  Child c;
  Spawn(&c, dir_, {"simulate", scene, "--events-csv", (out / "e.csv").string()});
  ASSERT_TRUE(WaitFor([&] { return HasEntryContaining(out, ".tmp-"); }));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // past t = 0.01 s
  ::kill(c.pid, SIGINT);
  EXPECT_EQ(c.Wait(), 130);
  EXPECT_NE(Slurp(dir_ / "child.err").find("guidesim simulate: interrupted (SIGINT) after"),
            std::string::npos)
      << Slurp(dir_ / "child.err");
  EXPECT_TRUE(fs::is_empty(out)) << fs::directory_iterator(out)->path();
}

// A run the guard stops (tests/app/guard_cli_test.cpp's runaway rock, past 1e6 m/s at
// t = 90 s): --csv keeps the rows of the sound steps before it, and the events CSV the
// transitions before it (here the start and one at t = 1 s), named in the note too.
TEST_F(ScriptCli, ABlowUpKeepsTheTransitionsBeforeItAsTheTelemetryCsvKeepsItsRows) {
  const std::string scene = Write("runaway.yaml", R"(guidesim: 1
duration: 100
fps: 1
gravity: [0, -10000, 0]
bodies:
  - name: rock
    shape: {sphere: {radius: 0.1}}
    velocity: [0, -100000, 0]
scripts:
  - name: s
    states:
      - name: a
        transitions: [{when: {time: 1}, to: b}]
      - name: b
)");
  const std::string csv = (dir_ / "t.csv").string(), events = (dir_ / "e.csv").string();
  const CmdResult r = Guidesim("simulate -q " + ShellQuote(scene) + " --csv " + ShellQuote(csv) +
                               " --events-csv " + ShellQuote(events));
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("moved too fast at t = 90.002 s"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(csv)) << "the telemetry rows before the blow-up are kept";
  ASSERT_TRUE(fs::exists(events)) << "the transitions before the blow-up are lost: " << r.err;
  EXPECT_EQ(Slurp(events), std::string(kHeader) + "\n0,s,,a,start\n1,s,a,b,time 1\n");
  EXPECT_NE(r.err.find(events), std::string::npos) << "the note names the events file: " << r.err;
}

}  // namespace
}  // namespace guidesim
