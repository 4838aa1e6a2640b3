// End-to-end tests of `gso run` and `gso params`, run as a user would run them.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/test_files.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

namespace {

namespace fs = std::filesystem;
using ::testing::AnyOf;
using ::testing::HasSubstr;

using Result = gso::testing_support::CommandResult;  // output: stdout and stderr

// Runs a shell command line, e.g. "cd / && VAR=1 gso ...".
Result shell(const std::string& command) { return gso::testing_support::runCommand("{ " + command + "; } 2>&1"); }

Result gso(const std::string& args) { return shell(std::string(GSO_EXE) + " " + args); }

using gso::testing_support::fnv1a64;
using gso::testing_support::readFile;
using gso::testing_support::writeScene;

fs::path tempDir(const std::string& name) { return gso::testing_support::freshDir("gso_cli_", name); }

const std::string kScenes = std::string(GSO_SOURCE_DIR) + "/scenes/";

// A double as gso writes it (shortest form that reads back the same), via the JSON library's writer.
std::string fmt(double v) { return nlohmann::json(v).dump(); }

// meta.json of run_dir rewritten to record `trace` as its trace.csv, as if the run had written it.
void vouchFor(const fs::path& run_dir, const std::string& trace) {
  nlohmann::json meta = nlohmann::json::parse(readFile(run_dir / "meta.json"));
  meta["trace"]["bytes"] = trace.size();
  meta["trace"]["fnv1a64"] = fnv1a64(trace);
  std::ofstream(run_dir / "meta.json", std::ios::binary) << meta.dump(2) << "\n";
}

TEST(Run, WritesTraceAndMetadata) {
  const fs::path d = tempDir("run");
  const Result r = gso("run " + kScenes + "sphere_sine.yaml --duration 4s --seed 5 --out " + (d / "out").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string trace = readFile(d / "out" / "trace.csv");
  const std::string header = trace.substr(0, trace.find('\n'));
  EXPECT_EQ(header,
            "t,x0,x1,x2,xn0,xn1,xn2,y0,y1,y2,reward,pos_x,pos_y,pos_z,quat_w,quat_x,quat_y,quat_z,vel_x,vel_y,vel_z,"
            "omega_x,omega_y,omega_z,speed,slider0,slider1,slider2,energy");
  // 4 s at 50 Hz control: 200 rows plus the header.
  EXPECT_EQ(std::count(trace.begin(), trace.end(), '\n'), 201);
  const auto meta = nlohmann::json::parse(readFile(d / "out" / "meta.json"));
  EXPECT_EQ(meta["status"], "complete");
  EXPECT_EQ(meta["seed"], 5);
  EXPECT_EQ(meta["params"]["seed"], 5);
  EXPECT_EQ(meta["params"]["duration"], 4.0);
  EXPECT_EQ(meta["params"]["robot"]["type"], "sphere");
  EXPECT_EQ(meta["params"]["physics"]["contact"]["friction"], 1.6);
  for (const char* k : {"mean_speed", "mean_abs_omega_z", "distance", "real_time_factor"}) {
    EXPECT_TRUE(meta["summary"].contains(k)) << k;
  }
  EXPECT_GT(meta["summary"]["mean_speed"].get<double>(), 0.05) << "the sine drive rolls it";
  EXPECT_FALSE(fs::exists(d / "out" / "trace.csv.tmp"));
}

// output.trace_from drops the rows before it and nothing else: the rows kept are the full trace's own, and the
// summary, taken at every control step, is the same.
TEST(Run, TraceFromKeepsTheFullTracesRowsAfterItAndTheSameSummary) {
  const fs::path d = tempDir("trace_from");
  const std::string run = "run " + kScenes + "sphere_homeokinetic.yaml --duration 4s --seed 2 --out ";
  Result r = gso(run + (d / "full").string());
  ASSERT_EQ(r.status, 0) << r.output;
  r = gso(run + (d / "late").string() + " --set output.trace_from=2.5");
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string full = readFile(d / "full" / "trace.csv"), late = readFile(d / "late" / "trace.csv");
  const size_t header_end = full.find('\n') + 1;
  const size_t from = full.find("\n2.5,") + 1;  // the row at t = 2.5 s (50 Hz rows: 0, 0.02, ...)
  ASSERT_NE(from, std::string::npos + 1);
  EXPECT_EQ(late, full.substr(0, header_end) + full.substr(from));
  const auto meta_full = nlohmann::json::parse(readFile(d / "full" / "meta.json"));
  const auto meta_late = nlohmann::json::parse(readFile(d / "late" / "meta.json"));
  EXPECT_EQ(meta_late["trace"]["rows"], 75);
  EXPECT_EQ(meta_full["trace"]["rows"], 200);
  for (const char* k : {"mean_speed", "mean_abs_omega_z", "distance", "displacement", "control_steps"}) {
    EXPECT_EQ(meta_late["summary"][k], meta_full["summary"][k]) << k;
  }
}

TEST(Run, SameSceneAndSeedGiveAByteIdenticalTrace) {
  const fs::path d = tempDir("det");
  for (const char* name : {"a", "b"}) {
    const Result r = gso("run " + kScenes +
                         "sphere_sine.yaml --duration 20s --seed 3 --set robot.initial.orientation=random --out " +
                         (d / name).string());
    ASSERT_EQ(r.status, 0) << r.output;
  }
  EXPECT_EQ(readFile(d / "a" / "trace.csv"), readFile(d / "b" / "trace.csv"));
  const Result r =
      gso("run " + kScenes + "sphere_sine.yaml --duration 20s --seed 4 --set robot.initial.orientation=random --out " +
          (d / "c").string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(readFile(d / "a" / "trace.csv"), readFile(d / "c" / "trace.csv")) << "the seed must matter";
}

struct BadInput {
  std::string scene;  // YAML text; empty: use sphere_sine.yaml
  std::string flags;
  std::string message;
};

void PrintTo(const BadInput& b, std::ostream* os) { *os << "'" << b.flags << "' -> '" << b.message << "'"; }

class BadInputTest : public ::testing::TestWithParam<BadInput> {};

TEST_P(BadInputTest, IsRefusedWithExit2AndNothingWritten) {
  const BadInput& b = GetParam();
  // One directory per case: ctest runs the cases in parallel.
  const fs::path d = tempDir(std::string("bad_") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
  const std::string scene = b.scene.empty() ? kScenes + "sphere_sine.yaml" : writeScene(d, b.scene);
  const fs::path out = d / "out";
  const Result r = gso("run " + scene + " --out " + out.string() + " " + b.flags);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr(b.message));
  EXPECT_FALSE(fs::exists(out)) << "nothing may be written for bad input";
}

INSTANTIATE_TEST_SUITE_P(
    Cli, BadInputTest,
    ::testing::Values(
        BadInput{"robot:\n  type: sphere\nphysics:\n  dtt: 0.01\n", "",
                 "scene.yaml:4: unknown key 'physics.dtt' (did you mean 'physics.dt'?)"},
        BadInput{"robot:\n  type: cube\n", "", "scene.yaml:2: key 'robot.type' = 'cube' is not one of: sphere, barrel"},
        BadInput{"physics:\n  dt: fast\n", "", "scene.yaml:2: key 'physics.dt' expects a real number [s], got 'fast'"},
        BadInput{"physics:\n  dt: 5\n", "", "scene.yaml:2: key 'physics.dt' = 5 is out of range [1e-05, 0.05] s"},
        BadInput{"controller:\n  type: constant\n  motors: [1, 0]\n", "",
                 "controller.motors has 2 entries but the sphere has 3 motors"},
        BadInput{"robot: [1, 2\n", "", "YAML syntax error"},
        BadInput{"", "--set physics.dt=0", "--set: key 'physics.dt' = 0 is out of range"},
        BadInput{"", "--set nope=1", "--set: unknown key 'nope'"},
        BadInput{"", "--seed -1", "--seed: key 'seed' = -1 is out of range"},
        BadInput{"", "--duration 5x", "--duration: key 'duration'"},
        BadInput{"", "--bogus", "The following argument was not expected: --bogus"},
        // Input that used to be misread or to escape the output directory.
        BadInput{"", "--set name=../../escaped", "key 'name' = '../../escaped' is not a plain name"},
        BadInput{"", "--set name=..", "key 'name' = '..' is not a plain name"},
        BadInput{"name: caf\xE9\n", "", "key 'name' is not valid UTF-8 text"},
        BadInput{"", "--seed ''", "--seed: key 'seed' expects an integer, got ''"},
        BadInput{"", "--duration ''", "--duration: key 'duration' expects a duration"},
        BadInput{"", "--set \"$(printf 'duration=1\\n---\\n2')\"", "holds 2 YAML documents, expects one"},
        BadInput{"robot:\n  type: sphere\n  range: 0.45\n", "", "scene.yaml:3: robot.range x robot.stop_factor"},
        // DEL and a C1 control named a directory; a byte order mark in a key was not shown.
        BadInput{"name: \"a\\x7fb\"\n", "", "key 'name' = 'a\\x7fb' is not a plain name"},
        BadInput{"name: \"a\\u0085b\"\n", "", "key 'name' = 'a\\u0085b' is not a plain name"},
        BadInput{"physics:\n  \xEF\xBB\xBF"
                 "dt: 0.01\n",
                 "", "scene.yaml:2: unknown key 'physics.\\ufeffdt'"}),
    [](const ::testing::TestParamInfo<BadInput>& info) { return "case" + std::to_string(info.index); });

// A run into a directory that holds an earlier run removes that run's files first, and says which: a run
// directory never mixes two runs (an old trace.csv beside a new error.json).
TEST(Run, AnEarlierRunsFilesAreRemovedFirstAndNamed) {
  const fs::path d = tempDir("stale");
  ASSERT_EQ(gso("run " + kScenes + "sphere_sine.yaml --duration 1s --out " + (d / "run").string()).status, 0);
  std::ofstream(d / "run" / "trace.csv.tmp") << "a killed run's";
  const Result r =
      gso("run " + kScenes + "sphere_sine.yaml --duration 1s --set physics.max_energy=1 --out " + (d / "run").string());
  EXPECT_EQ(r.status, 3) << r.output;
  EXPECT_THAT(r.output, HasSubstr("held an earlier run: removed its meta.json, trace.csv, trace.csv.tmp first"));
  EXPECT_TRUE(fs::exists(d / "run" / "error.json"));
  EXPECT_FALSE(fs::exists(d / "run" / "trace.csv"));
  EXPECT_FALSE(fs::exists(d / "run" / "meta.json"));
  // The scene argument is a path or a shipped scene's name, never empty.
  const Result empty = gso("run '' --out " + (d / "empty").string());
  EXPECT_EQ(empty.status, 2);
  EXPECT_THAT(empty.output, HasSubstr("scene: the argument is empty"));
  EXPECT_FALSE(fs::exists(d / "empty"));
}

// gso figure on run data that is damaged: a message, never a crash (a header-only Barrel trace segfaulted).
TEST(Cli, AFigureOfDamagedRunsSaysWhatIsWrong) {
  const fs::path d = tempDir("figure_damaged");
  const fs::path barrel = d / "paper" / "fig2_barrel" / "run-000";
  ASSERT_EQ(gso("run " + kScenes + "barrel_homeokinetic.yaml --duration 3s --out " + barrel.string()).status, 0);
  const std::string trace = readFile(barrel / "trace.csv");
  std::ofstream(barrel / "trace.csv", std::ios::binary) << trace.substr(0, trace.find('\n') + 1);
  const Result r = gso("figure fig2 --in " + (d / "paper").string() + " --out " + (d / "f2").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("trace.csv: 0 data rows after the header; at least 2 are needed"));
  EXPECT_FALSE(fs::exists(d / "f2.png"));
}

// Every figure reads its traces through one checked reader, so Figs. 2, 3 and 4 refuse
// the same damage with the same message, file and line (Fig. 3 drew a header-only trace as a missing curve, Fig. 2
// drew a nan time), and nothing of the figure is left (BASE.gp stood alone when gnuplot failed).
TEST(Cli, EveryFigureRefusesTheSameDamagedTraces) {
  const fs::path d = tempDir("figure_traces");
  const fs::path paper = d / "paper";
  ASSERT_EQ(gso("run " + kScenes + "barrel_homeokinetic.yaml --duration 3s --out " +
                (paper / "fig2_barrel" / "run-000").string())
                .status,
            0);
  for (const char* group : {"fig3_speed", "fig4_spin", "unguided"}) {
    ASSERT_EQ(gso("batch " + kScenes + "sphere_sine.yaml --runs 2 --set duration=2s --out " + (paper / group).string())
                  .status,
              0);
  }
  struct Damage {
    std::string name;
    std::function<std::string(const std::string&)> apply;  // trace text -> damaged text
    std::string message;                                   // after "FILE"
  };
  auto lines = [](const std::string& t, size_t n) {  // the header and n rows
    size_t at = 0;
    for (size_t k = 0; k <= n; ++k) at = t.find('\n', at) + 1;
    return t.substr(0, at);
  };
  auto nanTime = [](const std::string& t) {  // the second row's t (its first cell) = nan
    const size_t row = t.find('\n', t.find('\n') + 1) + 1;
    return t.substr(0, row) + "nan" + t.substr(t.find(',', row));
  };
  const std::vector<Damage> damages{
      {"header only", [&](const std::string& t) { return lines(t, 0); },
       "trace.csv: 0 data rows after the header; at least 2 are needed"},
      {"one row", [&](const std::string& t) { return lines(t, 1); },
       "trace.csv: 1 data row after the header; at least 2 are needed"},
      {"nan time", nanTime, "trace.csv:3: column 't' value 'nan' is not a finite number"}};
  for (const auto& [figure, run] :
       std::vector<std::pair<std::string, fs::path>>{{"fig2", paper / "fig2_barrel" / "run-000"},
                                                     {"fig3", paper / "fig3_speed" / "run-000"},
                                                     {"fig4", paper / "unguided" / "run-001"}}) {
    const std::string good = readFile(run / "trace.csv");
    for (const Damage& damage : damages) {
      std::ofstream(run / "trace.csv", std::ios::binary) << damage.apply(good);
      const fs::path base = d / ("f-" + figure);
      const Result r = gso("figure " + figure + " --in " + paper.string() + " --out " + base.string());
      EXPECT_EQ(r.status, 2) << figure << ", " << damage.name << "\n" << r.output;
      EXPECT_THAT(r.output, HasSubstr((run / "trace.csv").string().substr(0, (run / "trace.csv").string().size() - 9) +
                                      damage.message))
          << figure << ", " << damage.name;
      for (const char* ext : {".png", ".svg", ".pdf", ".gp", ".gp.partial"}) {
        EXPECT_FALSE(fs::exists(base.string() + ext)) << figure << ", " << damage.name << ": " << ext;
      }
    }
    std::ofstream(run / "trace.csv", std::ios::binary) << good;
  }
}

// --out names the figure's files: a directory would give hidden DIR/.png, .svg, .pdf and .gp.
TEST(Cli, AFigureOutThatNamesADirectoryIsRefused) {
  const fs::path d = tempDir("figure_out_dir");
  fs::create_directories(d / "figs");
  for (const std::string& out :
       std::vector<std::string>{(d / "figs").string() + "/", (d / "figs").string(), (d / "figs" / ".").string(),
                                (d / "figs").string() + "/.png"}) {
    const Result r = gso("figure fig3 --in " + (d / "paper").string() + " --out '" + out + "'");
    EXPECT_EQ(r.status, 2) << out << "\n" << r.output;
    EXPECT_THAT(r.output, HasSubstr("gso figure: --out '" + out + "' names a directory")) << out;
  }
  EXPECT_TRUE(fs::is_empty(d / "figs"));
}

// `gso run --video` checks every video.* setting before it simulates, not after the run, which would leave
// trace.csv and meta.json under their final names.
TEST(Cli, RunVideoRefusesBadVideoSettingsBeforeSimulating) {
  const fs::path d = tempDir("video_settings");
  for (const auto& [set, message] : std::vector<std::pair<std::string, std::string>>{
           {"--duration 2s --set video.width=17", "video: resolution 17x720 must be even in both directions"},
           {"--duration 2s --set video.start=100", "video.start = 100 s is after the end of the run (2 s)"},
           {"--duration 2s --set video.end=0.5 --set output.trace_from=1",
            "video.end = 0.5 s is before the first row of the trace (1 s, output.trace_from)"},
           {"--duration 2h --set video.fps=240 --set video.playback_speed=0.01", "would take 1.73e+08 frames"},
           {"--duration 2s --set video.encoder.crf=99", "video.crf"}}) {
    const Result r = gso("run " + kScenes + "sphere_sine.yaml --video " + set + " --out " + (d / "run").string());
    EXPECT_EQ(r.status, 2) << set << "\n" << r.output;
    EXPECT_THAT(r.output, HasSubstr(message)) << set;
    EXPECT_FALSE(fs::exists(d / "run")) << set << ": refused after simulating";
  }
}

// Two different batches started at once into one directory: one runs, the other is refused at
// once (both ran, splitting the runs between them). Whichever wins, every run is of one scene.
TEST(Cli, TwoBatchesStartedTogetherNeverBothRun) {
  const fs::path d = tempDir("two_batches");
  for (int round = 0; round < 3; ++round) {
    const fs::path out = d / ("mix" + std::to_string(round));
    const std::string a = std::string(GSO_EXE) + " batch " + kScenes + "sphere_homeokinetic.yaml --runs 6 --jobs 1 " +
                          "--set duration=5s --out " + out.string();
    const std::string b = std::string(GSO_EXE) + " batch " + kScenes + "sphere_unguided.yaml --runs 6 --jobs 1 " +
                          "--set duration=5s --out " + out.string();
    const Result r =
        shell("(" + a + " > " + (d / "a.log").string() + " 2>&1; echo $? > " + (d / "a.rc").string() + ") & (" + b +
              " > " + (d / "b.log").string() + " 2>&1; echo $? > " + (d / "b.rc").string() + ") & wait");
    ASSERT_EQ(r.status, 0) << r.output;
    const int ra = std::stoi(readFile(d / "a.rc")), rb = std::stoi(readFile(d / "b.rc"));
    EXPECT_EQ((ra == 0) + (rb == 0), 1) << "round " << round << ": exits " << ra << ", " << rb << "\n"
                                        << readFile(d / "a.log") << readFile(d / "b.log");
    const std::string refused = readFile(d / (ra == 0 ? "b.log" : "a.log"));
    EXPECT_THAT(refused, AnyOf(HasSubstr("that another gso process is running"), HasSubstr("holds a different batch")))
        << refused;
    const std::string scene = ra == 0 ? "sphere_homeokinetic" : "sphere_unguided";
    for (int i = 0; i < 6; ++i) {
      const fs::path meta = out / ("run-00" + std::to_string(i)) / "meta.json";
      ASSERT_TRUE(fs::exists(meta)) << meta;
      EXPECT_EQ(nlohmann::json::parse(readFile(meta))["scene"]["name"], scene) << meta;
    }
  }
}

// Two different sweeps started into one directory: the second is refused at once and the first completes with its
// own record; the same sweep started twice (as shards do) is not refused.
TEST(Cli, TwoDifferentSweepsIntoOneDirectoryNeverBothRun) {
  const fs::path d = tempDir("two_sweeps");
  const fs::path out = d / "sx";
  const std::string sweep = std::string(GSO_EXE) + " sweep " + kScenes +
                            "sphere_homeokinetic.yaml --runs 2 --jobs 1 --set duration=20m --out " + out.string();
  const Result r = shell("(" + sweep + " --grid robot.shell_mass=0.3,0.4 > " + (d / "a.log").string() +
                         " 2>&1; echo $? > " + (d / "a.rc").string() + ") & i=0; while [ ! -e " +
                         (out / "sweep.json").string() + " ] && [ $i -lt 1000 ]; do sleep 0.01; i=$((i+1)); done; " +
                         sweep + " --grid robot.shell_mass=0.3,0.5; echo \"second=$?\"; wait");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("second=2")) << r.output;
  EXPECT_THAT(r.output, AnyOf(HasSubstr("holds a different sweep that another gso process is running"),
                              HasSubstr("holds a different sweep (")))
      << r.output;
  EXPECT_EQ(readFile(d / "a.rc"), "0\n") << readFile(d / "a.log");
  EXPECT_THAT(readFile(out / "sweep.json"), HasSubstr("0.4"));
  EXPECT_FALSE(fs::exists(out / "robot.shell_mass=0.5")) << "no cell of the refused sweep";
}

// Two runs into one directory: the second is refused at once, naming the directory, and touches none of the
// first's files, which completes as if alone. The same lock keeps a lone run out of a batch's run directory.
TEST(Cli, TwoRunsIntoOneDirectoryNeverBothRun) {
  const fs::path d = tempDir("two_runs");
  const fs::path out = d / "c";
  const std::string first = std::string(GSO_EXE) + " run " + kScenes +
                            "sphere_homeokinetic.yaml --duration 20m --out " + out.string() + " > " +
                            (d / "first.log").string() + " 2>&1; echo $? > " + (d / "first.rc").string();
  const std::string second =
      std::string(GSO_EXE) + " run " + kScenes + "sphere_sine.yaml --duration 5m --out " + out.string();
  // The second starts once the first has written its trace's first rows, and must be refused before the first ends.
  auto waitFor = [](const fs::path& file) {  // at most 10 s
    return "i=0; while [ ! -e " + file.string() + " ] && [ $i -lt 1000 ]; do sleep 0.01; i=$((i+1)); done; ";
  };
  const Result r = shell("(" + first + ") & " + waitFor(out / "trace.csv.tmp") + second + "; echo \"second=$?\"; wait");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("second=2")) << r.output;
  EXPECT_THAT(r.output, HasSubstr("is being written by another run")) << r.output;
  EXPECT_EQ(readFile(d / "first.rc"), "0\n") << readFile(d / "first.log");
  EXPECT_EQ(nlohmann::json::parse(readFile(out / "meta.json"))["scene"]["name"], "sphere_homeokinetic");
  const Result again =
      gso("run " + kScenes + "sphere_homeokinetic.yaml --duration 20m --out " + (d / "alone").string());
  ASSERT_EQ(again.status, 0) << again.output;
  EXPECT_EQ(readFile(out / "trace.csv"), readFile(d / "alone" / "trace.csv")) << "the first run was not disturbed";

  // A lone run into a batch's run directory while the batch holds it.
  const fs::path batch = d / "batch";
  const std::string b = std::string(GSO_EXE) + " batch " + kScenes +
                        "sphere_homeokinetic.yaml --runs 1 --set duration=20m --out " + batch.string() + " > " +
                        (d / "batch.log").string() + " 2>&1; echo $? > " + (d / "batch.rc").string();
  const Result rb =
      shell("(" + b + ") & " + waitFor(batch / "run-000" / "trace.csv.tmp") + second.substr(0, second.find(" --out ")) +
            " --out " + (batch / "run-000").string() + "; echo \"lone=$?\"; wait");
  ASSERT_EQ(rb.status, 0) << rb.output;
  EXPECT_THAT(rb.output, HasSubstr("lone=2")) << rb.output;
  EXPECT_EQ(readFile(d / "batch.rc"), "0\n") << readFile(d / "batch.log");

  // Where the parent cannot hold .locks (here a file of that name; a read-only parent alike), the run locks itself.
  fs::create_directories(d / "ro");
  std::ofstream(d / "ro" / ".locks") << "";
  const Result fallback = gso("run " + kScenes + "sphere_sine.yaml --duration 2s --out " + (d / "ro" / "c").string());
  ASSERT_EQ(fallback.status, 0) << fallback.output;
  EXPECT_TRUE(fs::exists(d / "ro" / "c" / ".lock"));
}

// Messages name what was given, whole but at most about 80 characters of it, and say what is
// wrong with it.
TEST(Cli, MessagesNameWhatWasGivenInFewWords) {
  const fs::path d = tempDir("messages");
  Result r = gso("frob");
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.output, HasSubstr("gso: error: unknown command 'frob' (commands: run, params"));
  std::ofstream(d / "nul.yaml") << "name: \"a\\0b\"\n";
  r = gso("run " + (d / "nul.yaml").string() + " --duration 1s --out " + (d / "out").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.output, HasSubstr("key 'name' = 'a\\x00b' is not a plain name")) << "not cut at the NUL";
  r = gso("run sphere_sine --set physics.dt=" + std::string(100000, '7') + " --out " + (d / "out").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_LT(r.output.size(), 300u) << "a 100 000-digit value is named, not echoed";
  EXPECT_THAT(r.output, HasSubstr("(100000 characters)"));
  r = gso("run sphere_sine --set physics.dt=1e-400 --out " + (d / "out").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.output, HasSubstr("'1e-400' is too close to zero for a double (it would read as 0"));
  EXPECT_FALSE(fs::exists(d / "out"));
  // A trace whose last time is 1e300: the frame count in a few digits.
  ASSERT_EQ(gso("run sphere_sine --duration 1s --out " + (d / "run").string()).status, 0);
  std::string trace = readFile(d / "run" / "trace.csv");
  const size_t last = trace.rfind('\n', trace.size() - 2) + 1;
  trace = trace.substr(0, last) + "1e300" + trace.substr(trace.find(',', last));
  std::ofstream(d / "run" / "trace.csv", std::ios::binary) << trace;
  vouchFor(d / "run", trace);
  r = gso("render " + (d / "run").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("would take 3e+301 frames"));
  EXPECT_LT(r.output.size(), 400u);
}

// A --out holding a newline was printed raw (a line break in the report line), and gso merge of a
// batch.json holding runs 0 named a --runs flag merge does not have.
TEST(Cli, ReportLinesEscapePathsAndRecordsAreNamedByTheirFields) {
  const fs::path d = tempDir("messages_paths");
  const std::string out = (d / "a").string() + "\nb";
  Result r = gso("run sphere_sine --duration 0.1s --out \"$(printf '" + (d / "a").string() + "\\nb')\"");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(fs::exists(out));
  EXPECT_THAT(r.output, HasSubstr("-> " + (d / "a").string() + "\\nb\n"));
  ASSERT_EQ(gso("batch sphere_sine --runs 2 --set duration=0.1s --out " + (d / "batch").string()).status, 0);
  nlohmann::json record = nlohmann::json::parse(readFile(d / "batch" / "batch.json"));
  record["runs"] = 0;
  std::ofstream(d / "batch" / "batch.json") << record.dump(2);
  r = gso("merge " + (d / "batch").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr((d / "batch" / "batch.json").string() +
                                  ": the batch record has 'runs' = 0, not an integer from 1 to 1000000"));
  EXPECT_THAT(r.output, ::testing::Not(HasSubstr("--runs")));
}

TEST(Cli, NumbersOutOfReasonAreRefusedNotClampedOrIgnored) {
  const fs::path d = tempDir("numbers");
  for (const auto& [args, message] : std::vector<std::pair<std::string, std::string>>{
           {"reproduce --duration nan --no-video", "--duration 'nan' is not a number above 0 and at most 1000000"},
           {"reproduce --duration -5 --no-video", "--duration '-5' is not a number above 0"},
           {"reproduce --duration 1e-400 --no-video", "--duration '1e-400' is not a number above 0"},
           {"reproduce --barrel-duration nan --no-video", "--barrel-duration 'nan' is not a number above 0"},
           {"reproduce --runs -3 --no-video", "--runs '-3' is not an integer from 2 to 10000"},
           {"reproduce --runs 0 --no-video", "--runs '0' is not an integer from 2 to 10000"},
           // The text as typed, never a clamped or shifted number.
           {"batch sphere_sine --runs 99999999999999999999",
            "--runs '99999999999999999999' is not an integer from 1 to 1000000"},
           {"batch sphere_sine --runs 2000000", "--runs '2000000' is not an integer from 1 to 1000000"},
           {"batch sphere_sine --runs 1 --seed0 99999999999999999999",
            "--seed0 '99999999999999999999' is not an integer from 0 to 9223372036854775807"},
           {"batch sphere_sine --runs 2 --seed0 -5", "--seed0 '-5' is not an integer from 0"},
           {"batch sphere_sine --runs 2 --jobs 2x", "--jobs '2x' is not an integer from 0"},
           {"sweep sphere_sine --grid seed0=1 --runs 1e3", "--runs '1e3' is not an integer from 1 to 1000000"},
           {"batch sphere_sine --runs 2 --slurm --cpus-per-task 99999999999999999999",
            "--cpus-per-task '99999999999999999999' is not an integer from 1 to 4096"}}) {
    const Result r = gso(args + " --out " + (d / "out").string());
    EXPECT_EQ(r.status, 2) << args << "\n" << r.output;
    EXPECT_THAT(r.output, HasSubstr(message)) << args;
    EXPECT_FALSE(fs::exists(d / "out")) << args;
  }
  // Thousands of jobs are bounded by the runs and the machine, not started.
  const Result r = gso("batch sphere_sine --runs 3 --jobs 2000 --set duration=1s --out " + (d / "jobs").string());
  EXPECT_EQ(r.status, 0) << r.output;
}

TEST(Run, MissingSceneFileIsNamed) {
  const Result r = gso("run /nonexistent/scene.yaml");
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.output, HasSubstr("cannot read scene file '/nonexistent/scene.yaml'"));
}

TEST(Run, UnwritableOutputDirectoryIsNamed) {
  const fs::path d = tempDir("unwritable");
  std::ofstream(d / "file") << "x";
  const Result r = gso("run " + kScenes + "sphere_sine.yaml --duration 1s --out " + (d / "file" / "sub").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("cannot create directory '" + (d / "file" / "sub").string() + "'"));
}

TEST(Run, DivergenceIsReportedAndNotWrittenAsData) {
  const fs::path d = tempDir("diverge");
  // An energy limit below the resting energy (~16 J) trips the divergence check on the first test.
  const Result r =
      gso("run " + kScenes + "sphere_sine.yaml --duration 2s --set physics.max_energy=1 --out " + (d / "out").string());
  EXPECT_EQ(r.status, 3) << r.output;
  EXPECT_THAT(r.output, HasSubstr("mechanical energy"));
  EXPECT_FALSE(fs::exists(d / "out" / "trace.csv"));
  EXPECT_FALSE(fs::exists(d / "out" / "trace.csv.tmp"));
  EXPECT_FALSE(fs::exists(d / "out" / "meta.json"));
  const auto err = nlohmann::json::parse(readFile(d / "out" / "error.json"));
  EXPECT_EQ(err["status"], "diverged");
  EXPECT_EQ(err["quantity"], "energy");
}

TEST(Params, ListsEveryKeyWithUnitsAndOverrides) {
  const Result r = gso("params " + kScenes + "sphere_sine.yaml --set physics.dt=0.005");
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* k : {"robot.type", "controller.motors", "physics.contact.rolling_friction", "duration", "seed",
                        "robot.servo.variant", "N m s"}) {
    EXPECT_THAT(r.output, HasSubstr(k));
  }
  EXPECT_THAT(r.output, HasSubstr("* physics.dt"));
}

// Checks across keys (the robot's geometry, a controller list against the robot's motors) are made when the
// scene is opened, so gso params refuses what gso run would, naming where the value came from.
TEST(Scenes, ChecksAcrossKeysNameTheFileAndLine) {
  const fs::path d = tempDir("across");
  std::ofstream(d / "stops.yaml") << "robot:\n  type: sphere\n  range: 0.45\ncontroller: {type: sine}\n";
  Result r = gso("params " + (d / "stops.yaml").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr((d / "stops.yaml").string() + ":3: robot.range x robot.stop_factor puts the stops "
                                                                "outside the shell"));
  r = gso("params " + kScenes + "sphere_sine.yaml --set 'controller.amplitude=[0.1, 0.2]'");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("--set: controller.amplitude has 2 entries but the sphere has 3 motors"));
}

TEST(Scenes, ABareNameIsAShippedScene) {
  const fs::path d = tempDir("by_name");
  for (const char* name : {"sphere_sine", "fig3_speed.yaml"}) {
    const Result r = shell("cd / && " + std::string(GSO_EXE) + " params " + name);
    EXPECT_EQ(r.status, 0) << name << "\n" << r.output;
    EXPECT_THAT(r.output, HasSubstr("robot.type"));
  }
  // A file in the working directory comes first; its name is its own.
  std::ofstream(d / "sphere_sine.yaml")
      << "name: local_copy\nrobot:\n  type: barrel\ncontroller: {type: homeokinetic}\n";
  Result r = shell("cd " + d.string() + " && " + GSO_EXE + " params sphere_sine.yaml");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("barrel"));
  r = shell("cd " + d.string() + " && " + GSO_EXE + " run no_such_scene --out " + (d / "out").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("scene 'no_such_scene' not found: tried '" + (d / "no_such_scene").string() +
                                  "' and '" + kScenes + "no_such_scene.yaml'"));
  EXPECT_FALSE(fs::exists(d / "out"));
}

// A gso copied out of its build directory has neither an installed share/gso nor the build tree's pointer to the
// source: names and golden images are refused with what to do instead.
TEST(Scenes, AMovedBinaryWithoutItsTreesSaysWhatItLookedFor) {
  const fs::path d = tempDir("moved");
  fs::create_directories(d / "bin");
  fs::copy_file(GSO_EXE, d / "bin" / "gso");
  const std::string moved = (d / "bin" / "gso").string();
  Result r = shell(moved + " params sphere_sine");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("scene 'sphere_sine' is not a file, and no scenes directory was found "
                                  "(looked in '" +
                                  (d / "share" / "gso" / "scenes").string() + "')"));
  r = shell(moved + " params " + kScenes + "sphere_sine.yaml");
  EXPECT_EQ(r.status, 0) << "a path still works: " << r.output;
  r = shell(moved + " golden --update");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("knows no source tree to write tests/golden into; pass --dir DIR"));
  r = shell(moved + " reproduce --quick --out " + (d / "paper").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("gso reproduce: no scenes directory found"));
  EXPECT_FALSE(fs::exists(d / "paper"));
}

TEST(Scenes, EveryShippedSceneLoads) {
  for (const auto& e : fs::directory_iterator(std::string(GSO_SOURCE_DIR) + "/scenes")) {
    if (e.path().extension() != ".yaml") continue;
    const Result r = gso("params " + e.path().string());
    EXPECT_EQ(r.status, 0) << e.path() << "\n" << r.output;
  }
}

}  // namespace

namespace {

std::vector<std::vector<std::string>> readCsv(const fs::path& p) { return gso::testing_support::readCsvCells(p); }

TEST(Replay, ReproducesTheControllerColumnsOfTheRunThatRecordedIt) {
  const fs::path d = tempDir("replay");
  // 20 s: past the 1-s warm-up, so C, h, A, b and S have learned for 950 steps.
  Result r = gso("run " + kScenes + "sphere_homeokinetic.yaml --duration 20s --seed 11 --out " + (d / "run").string());
  ASSERT_EQ(r.status, 0) << r.output;
  r = gso("replay " + (d / "run" / "trace.csv").string() + " --scene " + kScenes +
          "sphere_homeokinetic.yaml --seed 11 --out " + (d / "replay").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const auto run = readCsv(d / "run" / "trace.csv");
  const auto rep = readCsv(d / "replay" / "trace.csv");
  ASSERT_EQ(run.size(), rep.size());
  int compared = 0;
  for (size_t c = 0; c < rep[0].size(); ++c) {
    const auto it = std::find(run[0].begin(), run[0].end(), rep[0][c]);
    ASSERT_NE(it, run[0].end()) << "replay column " << rep[0][c] << " is not in the run's trace";
    const size_t rc = static_cast<size_t>(it - run[0].begin());
    for (size_t k = 1; k < run.size(); ++k) {
      ASSERT_EQ(rep[k][c], run[k][rc]) << "column " << rep[0][c] << " row " << k;  // exactly, as text
    }
    ++compared;
  }
  EXPECT_GT(compared, 40) << "y, reward, C, h, A, b, S_D, xi, E, phi columns";

  // A replay's directory is not a run: gso render says so at once, naming its record's format.
  r = gso("render " + (d / "replay").string() + " --out " + (d / "replay.mp4").string());
  EXPECT_NE(r.status, 0);
  EXPECT_THAT(r.output, HasSubstr("is not a run: its meta.json is not a run's record: format \"gso-replay-1\""));
  EXPECT_FALSE(fs::exists(d / "replay.mp4"));
}

TEST(Replay, RefusesBadSensorFiles) {
  const fs::path d = tempDir("replay_bad");
  const std::string scene = " --scene " + kScenes + "sphere_homeokinetic.yaml --out " + (d / "out").string();
  std::ofstream(d / "nocols.csv") << "t,a,b\n0,1,2\n";
  Result r = gso("replay " + (d / "nocols.csv").string() + scene);
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.output, HasSubstr("nocols.csv:1: no column 'x0': the scene's robot (sphere) has 3 sensors, x0 .. x2"));
  std::ofstream(d / "nan.csv") << "x0,x1,x2\n0,0,1\n0,nan,1\n";
  r = gso("replay " + (d / "nan.csv").string() + scene);
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.output, HasSubstr("nan.csv:3: column 'x1' value 'nan' is not a finite number"));
  std::ofstream(d / "short.csv") << "x0,x1,x2\n0,0,1\n0,0\n";
  r = gso("replay " + (d / "short.csv").string() + scene);
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.output, HasSubstr("short.csv:3: missing column 'x2'"));
  EXPECT_FALSE(fs::exists(d / "out" / "trace.csv"));
  EXPECT_FALSE(fs::exists(d / "out" / "meta.json"));
}

}  // namespace

namespace {

TEST(Behaviour, TheSphereStartsRollingByItself) {
  // C = I, A = I, no reward, at rest, on the April-2007 contact (the figures' unguided Sphere): the homeokinetic
  // controller amplifies the sensor noise into a rolling mode. With seed 1 the first minute's mean speed is
  // 0.30 m/s and the Sphere rolls at 1-3 m/s from the third minute on (measured one-minute means: 0.58, 1.01, 0.80,
  // 1.34 m/s in minutes 2-5, 2.8 in minute 9). When exactly it takes over depends on round-off-level detail of the
  // trajectory (the onset is chaotic), so the test asks for a first minute below the rolling threshold (0.5 m/s)
  // and, within 18 minutes, one minute of rolling (> 1 m/s on average).
  const fs::path d = tempDir("behaviour");
  const Result r =
      gso("run " + kScenes + "sphere_unguided.yaml --duration 18m --seed 1 --set output.trace_every=50 --out " +
          (d / "out").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const auto rows = readCsv(d / "out" / "trace.csv");
  const size_t col = static_cast<size_t>(std::find(rows[0].begin(), rows[0].end(), "speed") - rows[0].begin());
  ASSERT_LT(col, rows[0].size());
  std::vector<double> sum(18, 0.0);
  std::vector<int> count(18, 0);
  for (size_t k = 1; k < rows.size(); ++k) {
    const size_t minute = std::min<size_t>(17, static_cast<size_t>(std::stod(rows[k][0]) / 60));
    sum[minute] += std::stod(rows[k][col]);
    ++count[minute];
  }
  ASSERT_GT(count[0], 0);
  EXPECT_LT(sum[0] / count[0], 0.5);
  double fastest = 0.0;
  for (size_t m = 1; m < sum.size(); ++m) {
    if (count[m] > 0) fastest = std::max(fastest, sum[m] / count[m]);
  }
  EXPECT_GT(fastest, 1.0);
}

}  // namespace

namespace {

std::string ffprobe(const fs::path& file) {
  return gso::testing_support::runCommand(
             "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
             "stream=codec_name,width,height,nb_read_frames,duration -of csv=p=0 " +
             file.string())
      .output;
}

const std::string kSmallVideo = " --set video.width=320 --set video.height=240 --set video.fps=10 --set video.msaa=0";

TEST(Video, RunWritesAnMp4ThatFfprobeReadsWhole) {
  const fs::path d = tempDir("video");
  const Result r = gso("run " + kScenes + "sphere_homeokinetic.yaml --duration 3s --video --out " +
                       (d / "run").string() + kSmallVideo);
  ASSERT_EQ(r.status, 0) << r.output;
  // 3 s of trace (last row at 2.98 s) at 10 fps: frames at 0, 0.1, ..., 2.9 s = 30 frames, 3.0 s of video.
  EXPECT_EQ(ffprobe(d / "run" / "video.mp4"), "h264,320,240,3.000000,30\n");
  EXPECT_FALSE(fs::exists(d / "run" / "video.mp4.tmp"));
}

// A trace kept from output.trace_from on is filmed from its first row; a start before that row is refused.
TEST(Video, ATraceThatStartsLateIsFilmedFromItsFirstRow) {
  const fs::path d = tempDir("video_late");
  Result r = gso("run " + kScenes + "sphere_homeokinetic.yaml --duration 3s --set output.trace_from=1 --video --out " +
                 (d / "run").string() + kSmallVideo);
  ASSERT_EQ(r.status, 0) << r.output;
  // Rows from 1.0 s to 2.98 s at 10 fps: frames at 1.0, 1.1, ..., 2.9 s.
  EXPECT_EQ(ffprobe(d / "run" / "video.mp4"), "h264,320,240,2.000000,20\n");
  r = gso("render " + (d / "run").string() + " --set video.start=0.5 --out " + (d / "early.mp4").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("video.start = 0.5 s is before the first row of the recording (1 s"));
  EXPECT_FALSE(fs::exists(d / "early.mp4"));
  r = gso("render " + (d / "run").string() + " --set video.end=0.5 --out " + (d / "early.mp4").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_THAT(r.output,
              HasSubstr("video.end = 0.5 s is before the first row of the recording (1 s, output.trace_from)"));
  EXPECT_FALSE(fs::exists(d / "early.mp4"));
  // Past the run's end is refused as video.start past it is; up to it films to the last row (2.98 s).
  r = gso("render " + (d / "run").string() + " --set video.end=4 --out " + (d / "late.mp4").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("video.end = 4 s is after the end of the recording (3 s); 0 films to the end"));
  EXPECT_FALSE(fs::exists(d / "late.mp4"));
  r = gso("run " + kScenes + "sphere_homeokinetic.yaml --duration 3s --set video.end=4 --video --out " +
          (d / "late").string() + kSmallVideo);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("video.end = 4 s is after the end of the run (3 s)"));
  EXPECT_FALSE(fs::exists(d / "late" / "trace.csv"));
  r = gso("render " + (d / "run").string() + " --set video.end=3 --out " + (d / "whole.mp4").string() + kSmallVideo);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(ffprobe(d / "whole.mp4"), "h264,320,240,2.000000,20\n");
}

// A trace edited by hand or damaged: gso render says which row is wrong, and films nothing.
// A trace that is not the one its meta.json records (cut short, a row dropped, another run's) is refused before a
// frame is drawn: the one check of a run's files against its record (store::checkRunFiles).
TEST(Video, RenderRefusesATraceItsRecordDoesNotVouchFor) {
  const fs::path d = tempDir("render_record");
  ASSERT_EQ(gso("run " + kScenes + "sphere_sine.yaml --duration 2s --out " + (d / "run").string()).status, 0);
  ASSERT_EQ(gso("run " + kScenes + "sphere_homeokinetic.yaml --duration 2s --out " + (d / "other").string()).status, 0);
  const std::string good = readFile(d / "run" / "trace.csv");
  const size_t second_row = good.find('\n', good.find('\n') + 1) + 1;
  const std::string dropped = good.substr(0, second_row) + good.substr(good.find('\n', second_row) + 1);
  const std::string render = "render " + (d / "run").string() + " --out " + (d / "v.mp4").string() + kSmallVideo;
  for (const auto& [trace, message] : std::vector<std::pair<std::string, std::string>>{
           {good.substr(0, good.size() / 2), "its trace.csv has another size than its meta.json records"},
           {dropped, "its trace.csv has another size than its meta.json records"},
           {readFile(d / "other" / "trace.csv"), "its trace.csv has another size than its meta.json records"},
           {std::string(good).replace(good.size() / 2, 1, good[good.size() / 2] == '1' ? "2" : "1"),
            "its trace.csv has another hash than its meta.json records"}}) {
    std::ofstream(d / "run" / "trace.csv", std::ios::binary) << trace;
    const Result r = gso(render);
    EXPECT_EQ(r.status, 2) << message << r.output;
    EXPECT_THAT(r.output, HasSubstr("'" + (d / "run").string() + "' holds no complete run: " + message));
    EXPECT_FALSE(fs::exists(d / "v.mp4"));
  }
  std::ofstream(d / "run" / "meta.json", std::ios::binary) << "{\"status\": \"complete\", \"params\"";
  const Result r = gso(render);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("holds no complete run: its meta.json is damaged: '" +
                                  (d / "run" / "meta.json").string() + "' is not valid JSON"));
  EXPECT_FALSE(fs::exists(d / "v.mp4"));
}

TEST(Video, RenderRefusesTracesItCannotFilmAndKeysThatAreNotVideo) {
  const fs::path d = tempDir("render_bad");
  ASSERT_EQ(gso("run " + kScenes + "sphere_sine.yaml --duration 2s --out " + (d / "run").string()).status, 0);
  const std::string good = readFile(d / "run" / "trace.csv");
  // Rows as cells; the columns by name.
  std::vector<std::vector<std::string>> rows;
  {
    std::istringstream in(good);
    std::string line;
    while (std::getline(in, line)) {
      rows.emplace_back();
      std::istringstream cells(line);
      std::string c;
      while (std::getline(cells, c, ',')) rows.back().push_back(c);
    }
  }
  auto column = [&](const std::string& name) {
    return static_cast<size_t>(std::find(rows[0].begin(), rows[0].end(), name) - rows[0].begin());
  };
  // The edited trace, and a meta.json that vouches for it (else the record's check refuses it first).
  auto writeWith = [&](size_t row, const std::vector<std::pair<std::string, std::string>>& cells) {
    auto copy = rows;
    for (const auto& [name, value] : cells) copy[row][column(name)] = value;
    std::string text;
    for (const auto& r : copy) {
      for (size_t i = 0; i < r.size(); ++i) text += (i ? "," : "") + r[i];
      text += "\n";
    }
    std::ofstream(d / "run" / "trace.csv", std::ios::binary) << text;
    vouchFor(d / "run", text);
  };
  const std::string render = "render " + (d / "run").string() + " --out " + (d / "v.mp4").string() + kSmallVideo;
  for (const auto& [cells, row, message] :
       std::vector<std::tuple<std::vector<std::pair<std::string, std::string>>, size_t, std::string>>{
           {{{"quat_w", "0"}, {"quat_x", "0"}, {"quat_y", "0"}, {"quat_z", "0"}},
            5,
            "data row 5 (t = 0.08 s): the orientation quaternion has length 0, not 1"},
           {{{"t", "0.02"}}, 3, "data row 3: t = 0.02 s is not after the row before (0.02 s)"},
           {{{"pos_x", "nan"}}, 4, "column 'pos_x' value 'nan' is not a finite number"},
           {{{"t", "1e7"}}, rows.size() - 1, "more than 1000000: set video.start and video.end"}}) {
    writeWith(row, cells);
    const Result r = gso(render);
    EXPECT_EQ(r.status, 2) << message << r.output;
    EXPECT_THAT(r.output, HasSubstr(message));
    EXPECT_FALSE(fs::exists(d / "v.mp4"));
  }
  std::ofstream(d / "run" / "trace.csv", std::ios::binary) << good;
  vouchFor(d / "run", good);
  const Result r = gso(render + " --set robot.type=barrel");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("--set 'robot.type=barrel': only video.* keys can be set"));
  EXPECT_EQ(gso(render).status, 0) << "the intact trace films";
}

TEST(Video, RenderFilmsARecordedRunAgainAtAnotherSpeedAndCamera) {
  const fs::path d = tempDir("render");
  Result r =
      gso("run " + kScenes + "barrel_homeokinetic.yaml --duration 4s --out " + (d / "run").string() + kSmallVideo);
  ASSERT_EQ(r.status, 0) << r.output;
  r = gso("render " + (d / "run").string() +
          " --camera top --set video.playback_speed=2 --set video.fps=10 "
          "--set video.width=320 --set video.height=240 --set video.msaa=0 --out " +
          (d / "top.mp4").string());
  ASSERT_EQ(r.status, 0) << r.output;
  // Duration = simulated time / playback speed: 4 s / 2 = 2 s, 20 frames.
  EXPECT_EQ(ffprobe(d / "top.mp4"), "h264,320,240,2.000000,20\n");
}

// What a browser needs to play a video as it downloads: H.264, 4:2:0, the index (moov) before the data.
TEST(Video, AFilmedRunIsBrowserPlayableAndTheSameWhenFilmedAgain) {
  const fs::path d = tempDir("video_same");
  Result r = gso("run " + kScenes + "sphere_homeokinetic.yaml --duration 3s --video --out " + (d / "run").string() +
                 kSmallVideo);
  ASSERT_EQ(r.status, 0) << r.output;
  const fs::path first = d / "run" / "video.mp4";
  const std::string pix = shell(
                              "ffprobe -v error -select_streams v:0 -show_entries stream=codec_name,pix_fmt "
                              "-of csv=p=0 " +
                              first.string())
                              .output;
  EXPECT_EQ(pix, "h264,yuv420p\n");
  EXPECT_TRUE(gso::testing_support::mp4IndexBeforeData(first));
  // Filmed again from the recorded run: the same decoded frames, however the threads were scheduled.
  r = gso("render " + (d / "run").string() + kSmallVideo + " --out " + (d / "again.mp4").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string a = gso::testing_support::decodedFrameHashes(first);
  EXPECT_EQ(std::count(a.begin(), a.end(), '\n'), 30) << a;
  EXPECT_EQ(a, gso::testing_support::decodedFrameHashes(d / "again.mp4"));
}

// An encoder that cannot start exits non-zero with the reason and leaves no file: an unknown preset is
// refused with the scene's other bad values (2); a destination libav cannot create fails when opened (4).
TEST(Video, AnEncoderThatCannotStartSaysWhyAndLeavesNoFile) {
  const fs::path d = tempDir("video_cannot");
  Result r = gso("run " + kScenes + "sphere_sine.yaml --duration 1s --out " + (d / "run").string());
  ASSERT_EQ(r.status, 0) << r.output;
  r = gso("render " + (d / "run").string() + " --set video.preset=warp");
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.output, HasSubstr("key 'video.preset' = 'warp' is not one of: ultrafast, superfast"));
  r = gso("render " + (d / "run").string() + " --set video.crf=60");
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.output, HasSubstr("key 'video.crf' = 60 is out of range [0, 51]"));
  EXPECT_FALSE(fs::exists(d / "run" / "video.mp4"));
  EXPECT_FALSE(fs::exists(d / "run" / "video.mp4.tmp"));
  // /proc takes no new files, not even from root (for whom every directory passes the access() check).
  r = gso("render " + (d / "run").string() + kSmallVideo + " --out /proc/gso-video.mp4");
  EXPECT_EQ(r.status, 4) << r.output;
  EXPECT_THAT(r.output, HasSubstr("video: cannot open '/proc/gso-video.mp4.tmp' for writing"));
  EXPECT_FALSE(fs::exists("/proc/gso-video.mp4"));
}

// A write that fails while the video is encoded (a full disk; here a file size limit, RLIMIT_FSIZE, that the
// trace and meta.json fit under and the video does not, with SIGXFSZ ignored so the write returns EFBIG): exit 4
// with the encoder's message and its cause, the run itself kept, and no video left, whole or partial.
TEST(Video, AFailedVideoWriteExitsWithItsCauseAndLeavesNoFile) {
  const fs::path d = tempDir("video_fails");
  const fs::path video = d / "run" / "video.mp4";
  // 150 blocks: 75 KiB in dash, 150 KiB in bash; the trace is 55 kB, the video about 400 kB.
  // 150 blocks: 75 KiB where the shell counts 512 bytes (dash), 150 KiB where it counts 1024 (bash); the trace
  // is 55 kB, the video about 500 kB.
  const std::string limit = "trap '' XFSZ; ulimit -f 150; ";
  const std::string big_video = " --set video.width=640 --set video.height=480 --set video.msaa=0";
  Result r = shell(limit + std::string(GSO_EXE) + " run " + kScenes + "sphere_sine.yaml --duration 2s --video --out " +
                   (d / "run").string() + big_video);
  EXPECT_EQ(r.status, 4) << r.output;
  EXPECT_THAT(r.output, HasSubstr("gso: error: video: "));
  EXPECT_THAT(r.output, HasSubstr(video.string()));
  EXPECT_THAT(r.output, HasSubstr("File too large"));
  EXPECT_TRUE(fs::exists(d / "run" / "meta.json")) << "the run itself completed";
  EXPECT_FALSE(fs::exists(video));
  EXPECT_FALSE(fs::exists(d / "run" / "video.mp4.tmp"));
  r = shell(limit + std::string(GSO_EXE) + " render " + (d / "run").string() + big_video);
  EXPECT_EQ(r.status, 4) << r.output;
  EXPECT_THAT(r.output, HasSubstr("File too large"));
  EXPECT_FALSE(fs::exists(video));
  EXPECT_FALSE(fs::exists(d / "run" / "video.mp4.tmp"));
}

TEST(Video, AShaderThatDoesNotCompileExitsWithTheFileAndTheLog) {
  const fs::path d = tempDir("video_shader");
  fs::create_directories(d / "shaders");
  for (const auto& e : fs::directory_iterator(std::string(GSO_SOURCE_DIR) + "/shaders")) {
    fs::copy_file(e.path(), d / "shaders" / e.path().filename());
  }
  std::ofstream(d / "shaders" / "sky.frag.glsl") << "#version 330 core\nvoid main() { floot t; }\n";
  Result r = gso("run " + kScenes + "sphere_sine.yaml --duration 1s --out " + (d / "run").string());
  ASSERT_EQ(r.status, 0) << r.output;
  r = shell("GSO_SHADER_DIR=" + (d / "shaders").string() + " " + GSO_EXE + " render " + (d / "run").string() +
            kSmallVideo);
  EXPECT_EQ(r.status, 4) << r.output;
  EXPECT_THAT(r.output, HasSubstr("gso: error: GLSL compile error in " + (d / "shaders" / "sky.frag.glsl").string() +
                                  " (program 'sky', fragment stage):"));
  EXPECT_THAT(r.output, HasSubstr("syntax error"));
  EXPECT_THAT(r.output, ::testing::Not(HasSubstr("internal error")));
  EXPECT_FALSE(fs::exists(d / "run" / "video.mp4"));
  EXPECT_FALSE(fs::exists(d / "run" / "video.mp4.tmp"));
}

TEST(Video, BadInputIsRefused) {
  const fs::path d = tempDir("video_bad");
  fs::create_directories(d / "empty");
  Result r = gso("render " + (d / "empty").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.output, HasSubstr("holds no complete run: not finished (no meta.json or error.json)"));
  r = gso("run " + kScenes + "sphere_sine.yaml --duration 1s --video --set video.codec=xvid --out " +
          (d / "a").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.output, HasSubstr("key 'video.codec' = 'xvid' is not one of: avc1, mp4v"));
  r = gso("run " + kScenes + "sphere_sine.yaml --duration 1s --video --set video.width=0 --out " + (d / "b").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.output, HasSubstr("key 'video.width' = 0 is out of range [16, 7680] px"));
  r = gso("run " + kScenes + "sphere_sine.yaml --duration 1s --video --set video.height=100000 --out " +
          (d / "c").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.output, HasSubstr("key 'video.height' = 100000 is out of range"));
  // The run directory without its trace.
  r = gso("run " + kScenes + "sphere_sine.yaml --duration 1s --out " + (d / "run").string());
  ASSERT_EQ(r.status, 0) << r.output;
  fs::remove(d / "run" / "trace.csv");
  r = gso("render " + (d / "run").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.output, HasSubstr("holds no complete run: its trace.csv is missing"));
  r = gso("run " + kScenes + "sphere_sine.yaml --duration 1s --out " + (d / "run2").string());
  ASSERT_EQ(r.status, 0) << r.output;
  r = gso("render " + (d / "run2").string() + " --out /nonexistent/dir/v.mp4");
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.output, HasSubstr("video: cannot write '/nonexistent/dir/v.mp4'"));
}

// gso render --out that is not an MP4 file (another extension, the run's own trace, a directory) is refused input
// naming --out, before the video module is loaded: no FFmpeg message, no file.
TEST(Video, RenderRefusesAnOutThatIsNotAnMp4File) {
  const fs::path d = tempDir("video_out");
  ASSERT_EQ(gso("run " + kScenes + "sphere_sine.yaml --duration 1s --out " + (d / "run").string()).status, 0);
  const std::string trace = readFile(d / "run" / "trace.csv");
  fs::create_directories(d / "dir.mp4");
  for (const auto& [out, message] : std::vector<std::pair<std::string, std::string>>{
           {(d / "v.txt").string(), "a video is an .mp4 file (gso writes MP4)"},
           {(d / "v.png").string(), "a video is an .mp4 file"},
           {(d / "run" / "trace.csv").string(), "a video is an .mp4 file"},
           {(d / ".mp4").string(), "a video is an .mp4 file"},
           {(d / "dir.mp4").string(), "is a directory"}}) {
    const Result r = gso("render " + (d / "run").string() + " --out " + out + kSmallVideo);
    EXPECT_EQ(r.status, 2) << out << r.output;
    EXPECT_THAT(r.output, HasSubstr("--out '" + out + "': " + message));
    EXPECT_THAT(r.output, ::testing::Not(HasSubstr("[")));  // libav's "[mp4 @ 0x...]" noise
  }
  EXPECT_EQ(readFile(d / "run" / "trace.csv"), trace);
  for (const char* f : {"v.txt", "v.txt.tmp", "v.png", "v.partial.txt", ".mp4", ".mp4.tmp"}) {
    EXPECT_FALSE(fs::exists(d / f)) << f;
  }
}

// A render stopped by SIGTERM or SIGINT removes its partial file and exits 128 + the signal; one killed (SIGKILL,
// which cannot be caught) leaves only video.mp4.tmp, which the next gso run into the directory removes and names.
// A stopped render left video.partial.mp4, kept without a word.
TEST(Video, AStoppedRenderLeavesNoPartialVideo) {
  const fs::path d = tempDir("video_stopped");
  ASSERT_EQ(gso("run " + kScenes + "sphere_sine.yaml --duration 60s --out " + (d / "run").string()).status, 0);
  const std::string film = std::string(GSO_EXE) + " render " + (d / "run").string() +
                           " --set video.width=640 --set video.height=480 --set video.fps=50";
  // env --default-signal: a shell's background job starts with SIGINT ignored, and gso keeps an ignored signal so.
  for (const auto& [signal, status] : std::vector<std::pair<std::string, int>>{{"TERM", 143}, {"INT", 130}}) {
    const Result r =
        shell("env --default-signal=INT " + film + " & p=$!; while [ ! -e " + (d / "run" / "video.mp4.tmp").string() +
              " ]; do sleep 0.05; done; sleep 0.3; kill -" + signal + " $p; wait $p");
    EXPECT_EQ(r.status, status) << signal << r.output;
    EXPECT_THAT(r.output, HasSubstr("gso: stopped by SIG" + signal + "; the file being written was removed"));
    EXPECT_FALSE(fs::exists(d / "run" / "video.mp4.tmp")) << signal;
    EXPECT_FALSE(fs::exists(d / "run" / "video.mp4")) << signal;
  }
  const Result killed = shell(film + " & p=$!; while [ ! -e " + (d / "run" / "video.mp4.tmp").string() +
                              " ]; do sleep 0.05; done; kill -KILL $p; wait $p");
  EXPECT_EQ(killed.status, 137) << killed.output;
  EXPECT_TRUE(fs::exists(d / "run" / "video.mp4.tmp"));
  const Result next = gso("run " + kScenes + "sphere_sine.yaml --duration 1s --out " + (d / "run").string());
  ASSERT_EQ(next.status, 0) << next.output;
  EXPECT_THAT(next.output, HasSubstr("held an earlier run: removed its meta.json, trace.csv, video.mp4.tmp first"));
  EXPECT_FALSE(fs::exists(d / "run" / "video.mp4.tmp"));
}

}  // namespace

namespace {

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

TEST(Reproduce, ATinyReproductionWritesEveryFigureAndAReportOfItsOwnNumbers) {
  const fs::path d = tempDir("reproduce");
  const Result r =
      gso("reproduce --runs 2 --duration 20 --barrel-duration 30 --no-video --jobs 2 --out " + (d / "paper").string());
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* f : {"fig2", "fig2_phi", "fig3", "fig4"}) {
    for (const char* ext : {".png", ".svg", ".pdf", ".gp"}) {
      const fs::path p = d / "paper" / "figures" / (std::string(f) + ext);
      EXPECT_TRUE(fs::exists(p)) << p;
      EXPECT_GT(fs::file_size(p), 1000u) << p;
    }
  }
  const std::string md = readFile(d / "paper" / "report.md");
  const std::string html = readFile(d / "paper" / "report.html");
  EXPECT_THAT(html, HasSubstr("<img alt='Fig. 3' src='figures/fig3.png'>"));
  const auto s = nlohmann::json::parse(readFile(d / "paper" / "summary.json"));
  for (const char* fig : {"fig3", "fig4"}) {
    const auto& f = s[fig];
    // The report states the criterion that the summary says was checked, and the check used it.
    std::ostringstream criterion;
    criterion << "criterion: ratio ≥ " << f["criterion"]["min_ratio"].get<double>() << " and p < "
              << f["criterion"]["max_p"].get<double>();
    EXPECT_THAT(md, HasSubstr(criterion.str())) << fig;
    EXPECT_EQ(f["pass"].get<bool>(), f["ratio"].get<double>() >= f["criterion"]["min_ratio"].get<double>() &&
                                         f["p_value"].get<double>() < f["criterion"]["max_p"].get<double>())
        << fig;
    EXPECT_EQ(f["guided"]["n"], 2);
    EXPECT_EQ(f["unguided"]["n"], 2);
    for (const std::string& number :
         {fixed(f["guided"]["mean"].get<double>(), 3), fixed(f["unguided"]["mean"].get<double>(), 3),
          "**" + fixed(f["ratio"].get<double>(), 2) + "**"}) {
      EXPECT_THAT(md, HasSubstr(number)) << fig;
      EXPECT_THAT(html, HasSubstr(number.substr(number.rfind('*') == std::string::npos ? 0 : 2, 4))) << fig;
    }
    // The run means in summary.json are the runs' own meta.json summaries.
    const auto meta = nlohmann::json::parse(
        readFile(d / "paper" / (std::string(fig) == "fig3" ? "fig3_speed" : "fig4_spin") / "run-001" / "meta.json"));
    const char* key = std::string(fig) == "fig3" ? "mean_speed" : "mean_abs_omega_z";
    EXPECT_EQ(f["guided"]["runs"][1].get<double>(), meta["summary"][key].get<double>());
  }
  EXPECT_THAT(md, HasSubstr(fixed(s["fig2"]["phi_range"].get<double>(), 2) + " rad"));

  // gso figure redraws one figure from the same runs.
  const Result f = gso("figure fig4 --in " + (d / "paper").string() + " --out " + (d / "again.png").string());
  ASSERT_EQ(f.status, 0) << f.output;
  EXPECT_GT(fs::file_size(d / "again.png"), 1000u);
  EXPECT_GT(fs::file_size(d / "again.svg"), 1000u);
  EXPECT_EQ(gso("figure fig9 --out " + (d / "x.png").string()).status, 2);
  // The same runs draw the same files, byte for byte: the PDF's creation date is set to the epoch.
  for (const char* ext : {".png", ".svg", ".pdf"}) {
    EXPECT_EQ(readFile(d / (std::string("again") + ext)),
              readFile(d / "paper" / "figures" / (std::string("fig4") + ext)))
        << ext;
  }
  EXPECT_THAT(readFile(d / "again.pdf"), HasSubstr("/CreationDate (D:19700101000000Z)"));
  // ... in any time zone (a POSIX TZ, so no zoneinfo file is needed).
  ASSERT_EQ(shell("TZ=CET-1 " + std::string(GSO_EXE) + " figure fig4 --in " + (d / "paper").string() + " --out " +
                  (d / "tz.png").string())
                .status,
            0);
  EXPECT_EQ(readFile(d / "tz.pdf"), readFile(d / "again.pdf"));
  // The times are in timing.json; summary.json holds only results, so a resumed reproduction writes it again
  // byte for byte.
  EXPECT_FALSE(s.contains("timing"));
  EXPECT_TRUE(nlohmann::json::parse(readFile(d / "paper" / "timing.json"))["wall_time_s"].is_number());
  const std::string summary = readFile(d / "paper" / "summary.json");
  ASSERT_EQ(
      gso("reproduce --runs 2 --duration 20 --barrel-duration 30 --no-video --jobs 2 --out " + (d / "paper").string())
          .status,
      0);
  EXPECT_EQ(readFile(d / "paper" / "summary.json"), summary);
  EXPECT_EQ(readFile(d / "paper" / "report.md"), md);

  // A group with a run missing is drawn from its complete runs, each at its own run number.
  fs::remove(d / "paper" / "unguided" / "run-000" / "meta.json");
  const Result m = gso("figure fig3 --in " + (d / "paper").string() + " --out " + (d / "missing").string());
  ASSERT_EQ(m.status, 0) << m.output;
  EXPECT_THAT(m.output, HasSubstr("1 of 2 runs have no meta.json"));
  const std::string gp = readFile(d / "missing.gp");
  const std::string unguided = gp.substr(gp.find("$unguided << EOD\n"), gp.find("$allg") - gp.find("$unguided"));
  EXPECT_EQ(std::count(unguided.begin(), unguided.end(), '\n'), 3) << unguided;  // header, one row, EOD
  EXPECT_THAT(unguided, HasSubstr("\n2.15 ")) << "run 2 (index 1) at its own place";
}

// The README's sweep, as a user types it on a fresh clone, then its figure.
TEST(Sweep, TheReadmesSweepAndItsFigure) {
  const fs::path d = tempDir("sweep");
  Result r =
      gso("sweep fig3_speed --grid reward.scale=1.5,3 --runs 4 --set duration=5m --jobs 2 --out " + (d / "D").string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("sweep of 2 cells: 8 runs complete"));
  const std::string runs = readFile(d / "D" / "runs.csv");
  EXPECT_EQ(std::count(runs.begin(), runs.end(), '\n'), 9);
  r = gso("figure sweep --in " + (d / "D").string() + " --x reward.scale --metric mean_speed");
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* ext : {".png", ".svg", ".pdf", ".gp"}) {
    const fs::path f = d / "D" / "figures" / (std::string("mean_speed-vs-reward.scale") + ext);
    EXPECT_TRUE(fs::exists(f)) << f;
    EXPECT_GT(fs::file_size(f), 1000u) << f;
  }
  // The figure's data are cells.csv's: each cell's mean is in the script.
  const std::string gp = readFile(d / "D" / "figures" / "mean_speed-vs-reward.scale.gp");
  const auto summary = nlohmann::json::parse(readFile(d / "D" / "reward.scale=3" / "summary.json"));
  EXPECT_THAT(gp, HasSubstr(fmt(summary["statistics"]["mean_speed"]["mean"].get<double>())));
  // Rerunning keeps every run.
  r = gso("sweep fig3_speed --grid reward.scale=1.5,3 --runs 4 --set duration=5m --out " + (d / "D").string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("(8 kept from before)"));

  // A path is never shell or gnuplot syntax.
  const std::string evil = (d / "x'; system('touch PWNED'); print '").string();
  r = shell("cd " + d.string() + " && " + GSO_EXE +
            " figure sweep --in D --x reward.scale --metric mean_speed --out \"" + evil + "\"");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_FALSE(fs::exists(d / "PWNED"));
  EXPECT_TRUE(fs::exists(evil + ".png"));

  // A newline would start a new gnuplot command: refused before anything is written.
  // (the path is made by printf: /bin/sh has no $'...')
  r = gso("figure sweep --in " + (d / "D").string() + " --x reward.scale --metric mean_speed --out \"$(printf '" +
          d.string() + "/a\\nsystem \\\"touch " + d.string() + "/PWNED\\\"\\n#')\"");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("holds a control character"));
  EXPECT_FALSE(fs::exists(d / "PWNED"));

  for (const auto& [args, message] : std::vector<std::pair<std::string, std::string>>{
           {"--x reward.nope --metric mean_speed", "--x 'reward.nope' is not a key of the sweep's grid (reward.scale)"},
           {"--x reward.scale --metric speed", "--metric 'speed': one of mean_speed, mean_abs_omega_z, distance"},
           {"--x reward.scale --metric mean_speed --by reward.scale", "--by must be another key than --x"},
           {"--x reward.scale --metric mean_speed --where reward.scale=3", "--where 'reward.scale=3': that key is --x"},
           {"--x reward.scale --metric mean_speed --where reward.nope=3",
            "--where 'reward.nope=3': expected KEY=VALUE"},
           {"--x reward.scale --metric first_sustained_rolling_s", "barrel_cells.csv' does not exist"}}) {
    r = gso("figure sweep --in " + (d / "D").string() + " " + args);
    EXPECT_EQ(r.status, 2) << args << r.output;
    EXPECT_THAT(r.output, HasSubstr(message)) << args;
  }
}

TEST(Sweep, BadInputIsRefusedWithExit2AndNothingWritten) {
  const fs::path d = tempDir("sweep_bad");
  const std::string sweep = "sweep fig3_speed --runs 2 --set duration=2s --out " + (d / "out").string();
  for (const auto& [args, message] : std::vector<std::pair<std::string, std::string>>{
           {"--grid reward.nope=1,2", "reward.nope"},
           {"--grid reward.scale=1,0", "--grid: key 'reward.scale' = 0 is out of range"},
           {"--grid reward.scale=1,2 --shard 3/2", "--shard '3/2': expected I/K with 1 <= I <= K"},
           {"--grid reward.scale=1,2 --shard 0/0", "--shard '0/0'"},
           {"--grid reward.scale=1,2 --partition x", "--partition needs --slurm"},
           {"--grid reward.scale=1,2 --slurm --shard 1/2", "--shard and --slurm"},
           {"--grid reward.scale=1,2 --slurm --time 'x;y' --dry-run", "--time 'x;y'"},
           {"--grid reward.scale=1,2 --slurm --sbatch-arg account", "--sbatch-arg 'account'"}}) {
    const Result r = gso(sweep + " " + args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.output;
    EXPECT_THAT(r.output, HasSubstr(message)) << args;
    EXPECT_FALSE(fs::exists(d / "out")) << args;
  }
  // Where Slurm is not installed (PATH without sbatch): refused before anything is written.
  const Result r =
      shell("PATH=/nonexistent " + std::string(GSO_EXE) + " " + sweep + " --grid reward.scale=1,2 --slurm");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("--slurm: sbatch not found on PATH"));
  EXPECT_FALSE(fs::exists(d / "out"));
  // A changed sweep in an existing directory.
  ASSERT_EQ(gso(sweep + " --grid reward.scale=1,2").status, 0);
  const std::string record = readFile(d / "out" / "sweep.json");
  const Result changed = gso(sweep + " --grid reward.scale=1,3");
  EXPECT_EQ(changed.status, 2) << changed.output;
  EXPECT_THAT(changed.output, HasSubstr("holds a different sweep"));
  EXPECT_EQ(readFile(d / "out" / "sweep.json"), record);
  EXPECT_FALSE(fs::exists(d / "out" / "reward.scale=3"));
}

TEST(Shard, ShardsOfABatchThenMergeAndTheMissingRunsNamed) {
  const fs::path d = tempDir("shard_cli");
  const std::string batch = "batch fig3_speed --runs 5 --set duration=3s --jobs 1 --out ";
  ASSERT_EQ(gso(batch + (d / "whole").string()).status, 0);
  Result r = gso(batch + (d / "sharded").string() + " --shard 1/2");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("shard 1/2: 3 complete"));
  EXPECT_THAT(r.output, HasSubstr("gso merge " + (d / "sharded").string() + " once every shard is done"));
  r = gso("merge " + (d / "sharded").string());
  EXPECT_EQ(r.status, 3) << r.output;
  EXPECT_THAT(r.output, HasSubstr("2 of 5 runs are not done"));
  EXPECT_THAT(r.output, HasSubstr((d / "sharded" / "run-001").string() + " (seed 1): not run"));
  EXPECT_THAT(r.output, HasSubstr((d / "sharded" / "run-003").string() + " (seed 3): not run"));
  EXPECT_FALSE(fs::exists(d / "sharded" / "summary.csv"));
  ASSERT_EQ(gso(batch + (d / "sharded").string() + " --shard 2/2").status, 0);
  r = gso("merge " + (d / "sharded").string());
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* f : {"summary.csv", "summary.json", "batch.json", "run-004/trace.csv"}) {
    EXPECT_TRUE(readFile(d / "whole" / f) == readFile(d / "sharded" / f)) << f;
  }
  r = gso("merge " + d.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.output, HasSubstr("holds neither a batch (batch.json) nor a sweep (sweep.json)"));
}

// --dry-run writes the array and merge scripts and prints the sbatch commands; nothing is submitted, and no
// Slurm is needed.
TEST(Slurm, ADryRunWritesTheScriptsAndPrintsTheCommands) {
  const fs::path d = tempDir("slurm_dry");
  const Result r = shell("PATH=/usr/bin:/bin " + std::string(GSO_EXE) +
                         " batch fig3_speed --runs 7 --set duration=3s --out " + (d / "B").string() +
                         " --slurm --dry-run --cpus-per-task 2 --max-parallel 3 --partition short --time 0:10:00 "
                         "--sbatch-arg=--account=lab");
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string job = readFile(d / "B" / "slurm" / "job.sh");
  EXPECT_THAT(job, HasSubstr("#SBATCH --array=1-4%3\n"));  // 7 runs / 2 CPUs per task
  EXPECT_THAT(job, HasSubstr("#SBATCH --cpus-per-task=2\n"));
  EXPECT_THAT(job, HasSubstr("#SBATCH --partition=short\n#SBATCH --time=0:10:00\n#SBATCH --account=lab\n"));
  EXPECT_THAT(job, HasSubstr("#SBATCH --output=" + (d / "B").string() + "/slurm/task-%a-%A.out\n"));
  EXPECT_THAT(job, HasSubstr("'batch' '" + std::string(GSO_SOURCE_DIR) + "/scenes/fig3_speed.yaml' '--runs' '7'"));
  EXPECT_THAT(job, HasSubstr("--shard \"${SLURM_ARRAY_TASK_ID}/4\" --jobs \"${SLURM_CPUS_PER_TASK:-2}\"\n"));
  const std::string merge = readFile(d / "B" / "slurm" / "merge.sh");
  EXPECT_THAT(merge, HasSubstr("'merge' '" + (d / "B").string() + "'\n"));
  EXPECT_THAT(r.output, HasSubstr("'sbatch' '--parsable' '" + (d / "B").string() + "/slurm/job.sh'"));
  EXPECT_THAT(r.output, HasSubstr("'--dependency=afterany:<job id>'"));
  EXPECT_THAT(r.output, HasSubstr("dry run: nothing submitted"));
  EXPECT_FALSE(fs::exists(d / "B" / "batch.json")) << "the tasks create the batch";
  EXPECT_EQ(0, shell("bash -n " + (d / "B" / "slurm" / "job.sh").string()).status) << "valid shell";
  // A path that would end the #SBATCH block and run as a command is refused; so is one sbatch cannot carry.
  for (const auto& [out, message] : std::vector<std::pair<std::string, std::string>>{
           {"\"$(printf '" + d.string() + "/b\\ntouch " + d.string() + "/PWNED\\n#')\"", "holds a control character"},
           {"'" + d.string() + "/with space'", "holds a space or '%'"}}) {
    const Result bad = gso("batch fig3_speed --runs 2 --set duration=3s --slurm --dry-run --out " + out);
    EXPECT_EQ(bad.status, 2) << out << bad.output;
    EXPECT_THAT(bad.output, HasSubstr(message)) << out;
  }
  EXPECT_FALSE(fs::exists(d / "PWNED"));
  EXPECT_FALSE(fs::exists(d / "with space"));
}

// A small tmpfs stands for a full disk: every command says why it failed and leaves no file under its final
// name. Skipped where the test cannot mount one (not root, or in a container without the capability).
TEST(Failure, AFullDiskIsReportedAndLeavesNoFinalFile) {
  const fs::path d = tempDir("full_disk");
  fs::create_directories(d / "disk");
  if (shell("mount -t tmpfs -o size=256k tmpfs " + (d / "disk").string()).status != 0) {
    GTEST_SKIP() << "cannot mount a tmpfs here (needs root and CAP_SYS_ADMIN)";
  }
  struct Unmount {
    fs::path p;
    ~Unmount() { shell("umount " + p.string()); }
  } unmount{d / "disk"};
  Result r = gso("run " + kScenes + "sphere_homeokinetic.yaml --duration 60s --out " + (d / "disk" / "run").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("trace.csv.tmp': No space left on device"));
  EXPECT_TRUE(fs::is_empty(d / "disk" / "run")) << "no trace.csv, meta.json or temporary";

  r = gso("batch " + kScenes + "sphere_homeokinetic.yaml --runs 3 --set duration=30s --out " +
          (d / "disk" / "batch").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("No space left on device"));
  EXPECT_FALSE(fs::exists(d / "disk" / "batch" / "summary.csv"));
  EXPECT_FALSE(fs::exists(d / "disk" / "batch" / "run-000" / "trace.csv"));

  ASSERT_EQ(gso("run " + kScenes + "sphere_sine.yaml --duration 3s --out " + (d / "run").string()).status, 0);
  r = gso("render " + (d / "run").string() + " --set video.width=640 --set video.height=480 --out " +
          (d / "disk" / "v.mp4").string());
  EXPECT_EQ(r.status, 4) << r.output;
  EXPECT_THAT(r.output, HasSubstr("No space left on device"));
  EXPECT_FALSE(fs::exists(d / "disk" / "v.mp4"));
}

// Under memory limits from too small to enough, a batch either completes, or stops with the reason (never a
// signal or an internal error), keeps its complete runs, and resumes without the limit.
// Where the limit bites depends on the C library's arenas, so a range of limits is tried (about 225 MB for 8 jobs
// here, since gso maps no video libraries for a batch).
// A batch killed (SIGKILL) in the middle of a run that writes checkpoints continues the run from its last one, and
// the run's trace and the batch's summaries are those of the batch never killed, to the byte: a 60-minute run
// killed at minute 59 does not start again from t = 0.
TEST(Failure, AKilledRunContinuesFromItsCheckpointToTheSameBytes) {
  const fs::path d = tempDir("checkpoint_kill");
  const std::string batch =
      "batch fig3_speed --runs 1 --set duration=20m --set output.checkpoint_every=60s --jobs 1 --out ";
  ASSERT_EQ(gso(batch + (d / "whole").string()).status, 0);
  const fs::path run = d / "killed" / "run-000";
  const Result killed =
      shell(std::string(GSO_EXE) + " " + batch + (d / "killed").string() + " > /dev/null 2>&1 & p=$!; while [ ! -e " +
            (run / "checkpoint.bin").string() + " ]; do sleep 0.01; done; kill -KILL $p; wait $p");
  EXPECT_EQ(killed.status, 137) << killed.output;
  ASSERT_TRUE(fs::exists(run / "checkpoint.bin"));
  EXPECT_FALSE(fs::exists(run / "meta.json")) << "killed before the run ended";
  const Result resumed = gso(batch + (d / "killed").string());
  ASSERT_EQ(resumed.status, 0) << resumed.output;
  EXPECT_THAT(resumed.output, HasSubstr("run-000: continued from its checkpoint"));
  EXPECT_TRUE(readFile(d / "whole" / "run-000" / "trace.csv") == readFile(run / "trace.csv"));
  for (const char* f : {"summary.csv", "summary.json"})
    EXPECT_EQ(readFile(d / "whole" / f), readFile(d / "killed" / f));
  EXPECT_FALSE(fs::exists(run / "checkpoint.bin")) << "a whole run keeps no checkpoint";
}

// gso run --resume continues a killed run from its checkpoint to the run never killed; without a checkpoint, or with
// another scene, it is refused (exit 2) and the directory left as it was.
TEST(Failure, GsoRunResumeContinuesAKilledRun) {
  const fs::path d = tempDir("run_resume");
  const std::string run = "run fig3_speed --duration 20m --set output.checkpoint_every=60s --out ";
  ASSERT_EQ(gso(run + (d / "whole").string()).status, 0);
  const Result killed =
      shell(std::string(GSO_EXE) + " " + run + (d / "killed").string() + " > /dev/null 2>&1 & p=$!; while [ ! -e " +
            (d / "killed" / "checkpoint.bin").string() + " ]; do sleep 0.01; done; kill -KILL $p; wait $p");
  EXPECT_EQ(killed.status, 137) << killed.output;
  Result r =
      gso("run fig4_spin --duration 20m --set output.checkpoint_every=60s --resume --out " + (d / "killed").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("it is of another run (other parameters, or another gso): it cannot be continued"));
  ASSERT_TRUE(fs::exists(d / "killed" / "checkpoint.bin"));
  r = gso(run + (d / "killed").string() + " --resume");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("continued from its checkpoint"));
  EXPECT_TRUE(readFile(d / "whole" / "trace.csv") == readFile(d / "killed" / "trace.csv"));
  EXPECT_FALSE(fs::exists(d / "killed" / "checkpoint.bin"));
  r = gso(run + (d / "none").string() + " --resume");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("there is none to continue from"));
  EXPECT_FALSE(fs::exists(d / "none")) << "refused before anything is made";
}

TEST(Failure, AMemoryLimitIsReportedAndTheBatchResumesAfterIt) {
  const fs::path d = tempDir("ulimit");
  int out_of_memory = 0;
  for (int mb = 100; mb <= 350; mb += 25) {
    SCOPED_TRACE(mb);
    const fs::path out = d / std::to_string(mb);
    const std::string batch = "batch " + kScenes + "sphere_sine.yaml --runs 16 --set duration=1s --out " + out.string();
    const Result r =
        shell("ulimit -v " + std::to_string(mb * 1000) + " && " + std::string(GSO_EXE) + " " + batch + " --jobs 8");
    if (r.status == 127) continue;  // the dynamic loader could not map gso's libraries: gso never ran
    EXPECT_THAT(r.output, ::testing::Not(HasSubstr("internal error"))) << r.output;
    ASSERT_TRUE(r.status == 0 || r.status == 2) << r.status << r.output;
    if (r.status == 2) {
      ++out_of_memory;
      EXPECT_THAT(r.output, HasSubstr("out of memory"));
      EXPECT_FALSE(fs::exists(out / "summary.csv"));
      // Nothing half-written under a final name: a trace.csv is whole (a run killed between its trace and
      // its meta.json is incomplete, and redone on resume).
      for (const auto& e : fs::recursive_directory_iterator(out)) {
        if (e.path().filename() != "trace.csv") continue;
        const std::string trace = readFile(e.path());
        EXPECT_TRUE(!trace.empty() && trace.back() == '\n') << e.path();
      }
      const Result again = gso(batch + " --jobs 2");
      EXPECT_EQ(again.status, 0) << again.output;
      EXPECT_TRUE(fs::exists(out / "summary.csv"));
    }
  }
  if (out_of_memory == 0) GTEST_SKIP() << "no limit from 100 to 350 MB made this batch run out of memory here";
}

}  // namespace

namespace {

TEST(Analyse, RefusesAnUnknownMeasureSetAndAMissingStudy) {
  const fs::path d = tempDir("analyse");
  Result r = gso("analyse nope " + d.string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("unknown measure set 'nope' (barrel, sphere)"));
  r = gso("analyse sphere " + (d / "missing").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("missing': not a directory (the Sphere study's output)"));
  fs::create_directories(d / "empty");
  r = gso("analyse sphere " + (d / "empty").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("no cells"));
}

}  // namespace
