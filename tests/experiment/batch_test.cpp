#include "experiment/batch.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include "support/test_files.h"

#include "core/error.h"

namespace gso::experiment {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// A random initial orientation makes every seed a different run, so a wrong seed shows in the traces.
const char* kShortScene =
    "robot: {type: sphere, initial: {orientation: random}}\n"
    "controller: {type: sine}\n"
    "duration: 3s\n";

using gso::testing_support::readFile;
using gso::testing_support::writeScene;

fs::path tempDir(const std::string& name) { return gso::testing_support::freshDir("gso_batch_", name); }

nlohmann::json readJson(const fs::path& p) { return nlohmann::json::parse(readFile(p)); }

// summary.json without the one part that is allowed to differ between identical batches.
nlohmann::json summaryWithoutTiming(const fs::path& dir) {
  nlohmann::json j = readJson(dir / "summary.json");
  EXPECT_TRUE(j.contains("timing"));
  j.erase("timing");
  return j;
}

std::string runDir(int i) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "run-%03d", i);
  return buf;
}

void expectSameResults(const fs::path& a, const fs::path& b, int runs) {
  for (int i = 0; i < runs; ++i) {
    SCOPED_TRACE(runDir(i));
    const std::string trace = readFile(a / runDir(i) / "trace.csv");
    EXPECT_FALSE(trace.empty());
    EXPECT_TRUE(trace == readFile(b / runDir(i) / "trace.csv"));  // not EXPECT_EQ: no megabyte diffs
  }
  EXPECT_EQ(summaryWithoutTiming(a), summaryWithoutTiming(b));
}

const auto userErrorOf = testing_support::errorOf<UserError>;

BatchOptions options(const std::string& scene, const fs::path& out, long long runs, int jobs) {
  BatchOptions o;
  o.scene_file = scene;
  o.runs = runs;
  o.jobs = jobs;
  o.out_dir = out.string();
  return o;
}

TEST(Batch, ResultsDoNotDependOnTheNumberOfThreads) {
  const fs::path d = tempDir("jobs");
  const std::string scene = writeScene(d, kShortScene);
  BatchOptions o = options(scene, d / "one", 4, 1);
  o.seed0 = 5;
  const BatchResult r1 = runBatch(o);
  o.jobs = 2;
  o.out_dir = (d / "two").string();
  const BatchResult r2 = runBatch(o);

  EXPECT_EQ(r1.complete, 4);
  EXPECT_EQ(r1.failed, 0);
  EXPECT_EQ(r1.skipped_existing, 0);
  EXPECT_EQ(r2.complete, 4);
  expectSameResults(d / "one", d / "two", 4);

  // Run i has seed seed0 + i, recorded in its params, and different seeds give different runs.
  EXPECT_EQ(readJson(d / "one" / "run-000" / "meta.json")["params"]["seed"], 5);
  EXPECT_EQ(readJson(d / "one" / "run-003" / "meta.json")["params"]["seed"], 8);
  EXPECT_TRUE(readFile(d / "one" / "run-000" / "trace.csv") != readFile(d / "one" / "run-001" / "trace.csv"));

  const nlohmann::json s = readJson(d / "one" / "summary.json");
  EXPECT_EQ(s["runs"], 4);
  EXPECT_EQ(s["complete"], 4);
  EXPECT_EQ(s["failed"], 0);
  EXPECT_TRUE(s["failures"].empty());
  for (const char* key : {"mean_speed", "mean_abs_omega_z", "distance"}) {
    EXPECT_TRUE(s["statistics"][key]["mean"].is_number()) << key;
    EXPECT_GT(s["statistics"][key]["std"].get<double>(), 0.0) << key;
  }
  const nlohmann::json batch = readJson(d / "one" / "batch.json");
  EXPECT_EQ(batch["runs"], 4);
  EXPECT_EQ(batch["seed0"], 5);
  EXPECT_EQ(batch["params"]["seed"], 5);

  std::istringstream csv(readFile(d / "one" / "summary.csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "run,seed,status,mean_speed,std_speed,mean_abs_omega_z,distance,wall_time");
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(std::getline(csv, line));
    EXPECT_THAT(line, ::testing::StartsWith(std::to_string(i) + "," + std::to_string(5 + i) + ",complete,"));
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), 7);
  }
  EXPECT_FALSE(std::getline(csv, line));
}

TEST(Batch, ResumeRedoesOnlyIncompleteRuns) {
  const fs::path d = tempDir("resume");
  const std::string scene = writeScene(d, kShortScene);
  const BatchOptions o = options(scene, d / "out", 6, 2);
  ASSERT_EQ(runBatch(o).complete, 6);
  fs::copy(d / "out", d / "through", fs::copy_options::recursive);

  fs::remove(d / "out" / "run-002" / "meta.json");
  fs::remove_all(d / "out" / "run-004");
  fs::resize_file(d / "out" / "run-003" / "trace.csv", 100);
  fs::remove(d / "out" / "run-003" / "meta.json");
  BatchOptions again = o;
  again.progress = true;  // off a terminal: one line per run
  ::testing::internal::CaptureStderr();
  const BatchResult r = runBatch(again);
  const std::string log = ::testing::internal::GetCapturedStderr();
  EXPECT_THAT(log, HasSubstr("run-003 (seed 3): complete"));
  EXPECT_THAT(log, HasSubstr("kept 3 complete runs"));
  EXPECT_THAT(log, ::testing::Not(HasSubstr("run-001")));

  EXPECT_EQ(r.complete, 6);
  EXPECT_EQ(r.failed, 0);
  EXPECT_EQ(r.skipped_existing, 3);
  expectSameResults(d / "out", d / "through", 6);
}

TEST(Batch, ChangedSceneFileRerunsEveryRun) {
  const fs::path d = tempDir("changed");
  const std::string scene = writeScene(d, kShortScene);
  const BatchOptions o = options(scene, d / "out", 2, 2);
  runBatch(o);
  const std::string before = readFile(d / "out" / "run-000" / "trace.csv");
  writeScene(d, std::string(kShortScene) + "physics: {contact: {rolling_friction: 0.3}}\n");

  const BatchResult r = runBatch(o);
  EXPECT_EQ(r.skipped_existing, 0);
  EXPECT_EQ(r.complete, 2);
  EXPECT_TRUE(readFile(d / "out" / "run-000" / "trace.csv") != before);
  EXPECT_EQ(readJson(d / "out" / "run-000" / "meta.json")["params"]["physics"]["contact"]["rolling_friction"], 0.3);
}

TEST(Batch, SigkillLosesOnlyTheRunsInFlight) {
  const fs::path d = tempDir("sigkill");
  // 60 s runs write more than one trace buffer (1 MB), so a run in flight has a partial trace.csv.tmp.
  const std::string scene =
      writeScene(d,
                 "robot: {type: sphere, initial: {orientation: random}}\ncontroller: {type: sine}\n"
                 "duration: 60s\n");
  const BatchOptions o = options(scene, d / "killed", 6, 2);

  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  ASSERT_NE(pid, -1);
  if (pid == 0) {
    try {
      runBatch(o);
    } catch (...) {
      _exit(1);
    }
    _exit(0);
  }
  // Kill at 1.5 times the first finished run's duration, whatever this machine's speed or load: some runs
  // are then complete and others in flight. A 10 s cap keeps a broken child from hanging the test.
  auto anyComplete = [&] {
    for (int i = 0; i < 6; ++i) {
      if (fs::exists(d / "killed" / runDir(i) / "meta.json")) return true;
    }
    return false;
  };
  while (!anyComplete() && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(10)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  std::this_thread::sleep_for((std::chrono::steady_clock::now() - t0) / 2);
  ::kill(pid, SIGKILL);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(WIFSIGNALED(status)) << "the batch finished before the kill";

  int complete_at_kill = 0;
  for (int i = 0; i < 6; ++i) {
    const fs::path run = d / "killed" / runDir(i);
    // meta.json is written last and marks a complete run: it never stands without its trace. A run
    // killed between the trace's rename and meta.json's has a trace but no meta.json: incomplete, redone.
    if (fs::exists(run / "meta.json")) {
      ++complete_at_kill;
      EXPECT_TRUE(fs::exists(run / "trace.csv")) << run;
    }
  }
  EXPECT_FALSE(fs::exists(d / "killed" / "summary.json"));
  EXPECT_GE(complete_at_kill, 1);
  EXPECT_LT(complete_at_kill, 6);

  const BatchResult resumed = runBatch(o);
  EXPECT_EQ(resumed.complete, 6);
  EXPECT_EQ(resumed.skipped_existing, complete_at_kill);
  BatchOptions through = o;
  through.out_dir = (d / "through").string();
  runBatch(through);
  expectSameResults(d / "killed", d / "through", 6);
}

TEST(Batch, DivergingRunsAreRecordedAsFailures) {
  const fs::path d = tempDir("diverge");
  const std::string scene = writeScene(d, kShortScene);
  BatchOptions o = options(scene, d / "out", 3, 2);
  o.overrides = {"physics.max_energy=1"};  // below the resting energy (~16 J): every run diverges at once
  const BatchResult r = runBatch(o);

  EXPECT_EQ(r.complete, 0);
  EXPECT_EQ(r.failed, 3);
  const nlohmann::json s = readJson(d / "out" / "summary.json");
  EXPECT_EQ(s["failed"], 3);
  ASSERT_EQ(s["failures"].size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(s["failures"][i]["run"], i);
    EXPECT_EQ(s["failures"][i]["seed"], i);
    EXPECT_THAT(s["failures"][i]["error"].get<std::string>(), HasSubstr("energy"));
    EXPECT_TRUE(fs::exists(d / "out" / runDir(i) / "error.json"));
  }
  EXPECT_TRUE(s["statistics"]["mean_speed"]["mean"].is_null());
  EXPECT_TRUE(s["statistics"]["distance"]["std"].is_null());
  EXPECT_EQ(readFile(d / "out" / "summary.csv"),
            "run,seed,status,mean_speed,std_speed,mean_abs_omega_z,distance,wall_time\n"
            "0,0,failed,,,,,\n1,1,failed,,,,,\n2,2,failed,,,,,\n");

  // Deterministic, so a rerun fails the same way.
  EXPECT_EQ(runBatch(o).failed, 3);
  EXPECT_EQ(summaryWithoutTiming(d / "out")["failures"], s["failures"]);
}

TEST(Batch, BadInputIsRefusedBeforeAnythingIsWritten) {
  const fs::path d = tempDir("bad");
  const std::string scene = writeScene(d, kShortScene);

  EXPECT_EQ(userErrorOf([&] { runBatch(options(scene, d / "zero", 0, 1)); }), "--runs must be at least 1, got 0");
  EXPECT_FALSE(fs::exists(d / "zero"));
  EXPECT_THAT(userErrorOf([&] { runBatch(options(scene, d / "neg", 2, -1)); }), HasSubstr("--jobs must be at least 0"));
  EXPECT_FALSE(fs::exists(d / "neg"));
  EXPECT_THAT(userErrorOf([&] { runBatch(options((d / "missing.yaml").string(), d / "nofile", 2, 1)); }),
              HasSubstr("missing.yaml"));
  EXPECT_FALSE(fs::exists(d / "nofile"));
  BatchOptions typo = options(scene, d / "typo", 2, 1);
  typo.overrides = {"physics.no_such_key=1"};
  EXPECT_THAT(userErrorOf([&] { runBatch(typo); }), HasSubstr("physics.no_such_key"));
  EXPECT_FALSE(fs::exists(d / "typo"));

  std::ofstream(d / "plain_file") << "x";
  const fs::path under_file = d / "plain_file" / "out";
  EXPECT_THAT(userErrorOf([&] { runBatch(options(scene, under_file, 2, 1)); }), HasSubstr(under_file.string()));

  BatchOptions o = options(scene, d / "out", 2, 2);
  runBatch(o);
  const std::string record = readFile(d / "out" / "batch.json");
  BatchOptions other = o;
  other.overrides = {"physics.contact.friction=0.8"};
  const std::string msg = userErrorOf([&] { runBatch(other); });
  EXPECT_THAT(msg, HasSubstr((d / "out").string()));
  EXPECT_THAT(msg, HasSubstr("different batch"));
  EXPECT_THAT(msg, HasSubstr("overrides was [], now [\"physics.contact.friction=0.8\"]"));
  other = o;
  other.runs = 3;
  EXPECT_THAT(userErrorOf([&] { runBatch(other); }), HasSubstr("runs was 2, now 3"));
  EXPECT_EQ(readFile(d / "out" / "batch.json"), record);
  EXPECT_EQ(runBatch(o).skipped_existing, 2);  // the identical command still resumes
}

}  // namespace
}  // namespace gso::experiment
