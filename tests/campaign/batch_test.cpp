#include "campaign/batch.h"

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
#include "core/file_lock.h"

namespace gso::campaign {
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

// summary.json holds nothing that differs between identical batches: the times are in timing.json.
nlohmann::json summaryOf(const fs::path& dir) {
  nlohmann::json j = readJson(dir / "summary.json");
  EXPECT_FALSE(j.contains("timing"));
  EXPECT_TRUE(readJson(dir / "timing.json")["run_wall_time_sum_s"].is_number());
  return j;
}

// Runs the batch with its progress on (off a terminal: one line per run) and returns its result and what it
// printed.
std::pair<BatchResult, std::string> runBatchLogged(BatchOptions o) {
  o.progress = true;
  ::testing::internal::CaptureStderr();
  const BatchResult r = runBatch(o);
  return {r, ::testing::internal::GetCapturedStderr()};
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
  EXPECT_EQ(summaryOf(a), summaryOf(b));
  EXPECT_EQ(readFile(a / "summary.json"), readFile(b / "summary.json"));
  EXPECT_EQ(readFile(a / "summary.csv"), readFile(b / "summary.csv"));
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
  EXPECT_EQ(line, "run,seed,status,mean_speed,std_speed,mean_abs_omega_z,distance");
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(std::getline(csv, line));
    EXPECT_THAT(line, ::testing::StartsWith(std::to_string(i) + "," + std::to_string(5 + i) + ",complete,"));
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), 6);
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
  const auto [r, log] = runBatchLogged(o);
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

// 60 s runs write more than one trace buffer (1 MB), so a run in flight has a partial trace.csv.tmp.
const char* kMinuteScene =
    "robot: {type: sphere, initial: {orientation: random}}\ncontroller: {type: sine}\n"
    "duration: 60s\n";

// Runs the batch in a child process and kills it with SIGKILL at 1.5 times the time `done` took to become
// true, whatever this machine's speed or load: some runs are then complete and others in flight. A 10 s cap
// keeps a broken child from hanging the test. Returns the child's wait status.
int killBatchPartWay(const BatchOptions& o, const std::function<bool()>& done) {
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid == -1) {
    ADD_FAILURE() << "fork failed";
    return -1;  // never kill(-1, ...)
  }
  if (pid == 0) {
    try {
      runBatch(o);
    } catch (...) {
      _exit(1);
    }
    _exit(0);
  }
  while (!done() && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(10)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  std::this_thread::sleep_for((std::chrono::steady_clock::now() - t0) / 2);
  ::kill(pid, SIGKILL);
  int status = 0;
  EXPECT_EQ(::waitpid(pid, &status, 0), pid);
  return status;
}

TEST(Batch, SigkillLosesOnlyTheRunsInFlight) {
  const fs::path d = tempDir("sigkill");
  const BatchOptions o = options(writeScene(d, kMinuteScene), d / "killed", 6, 2);
  const int status = killBatchPartWay(o, [&] {
    for (int i = 0; i < 6; ++i) {
      if (fs::exists(d / "killed" / runDir(i) / "meta.json")) return true;
    }
    return false;
  });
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
            "run,seed,status,mean_speed,std_speed,mean_abs_omega_z,distance\n"
            "0,0,failed,,,,\n1,1,failed,,,,\n2,2,failed,,,,\n");

  // Deterministic, so a rerun fails the same way.
  EXPECT_EQ(runBatch(o).failed, 3);
  EXPECT_EQ(summaryOf(d / "out")["failures"], s["failures"]);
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
  EXPECT_THAT(msg, HasSubstr("override_values was {}, now {\"physics.contact.friction\":\"0.8\"}"));
  other = o;
  other.runs = 3;
  EXPECT_THAT(userErrorOf([&] { runBatch(other); }), HasSubstr("runs was 2, now 3"));
  EXPECT_EQ(readFile(d / "out" / "batch.json"), record);
  EXPECT_EQ(runBatch(o).skipped_existing, 2);  // the identical command still resumes
}

TEST(Shard, TextIsParsedAndBadOnesAreRefused) {
  const Shard s = parseShard("2/3");
  EXPECT_EQ(s.index, 2);
  EXPECT_EQ(s.count, 3);
  EXPECT_TRUE(s.owns(1));
  EXPECT_TRUE(s.owns(4));
  EXPECT_FALSE(s.owns(2));
  EXPECT_TRUE(parseShard("1/1").whole());
  for (const char* bad :
       {"3/2", "0/0", "0/2", "1/0", "2", "a/b", "-1/2", "1/2/3", "", "1 /2", "99999999999999999999/1"}) {
    EXPECT_THAT(userErrorOf([&] { parseShard(bad); }),
                HasSubstr(std::string("--shard '") + bad + "': expected I/K with 1 <= I <= K"))
        << bad;
  }
}

// Shards run side by side on one directory (threads here, processes or machines on a cluster) and a merge
// give the very bytes one whole batch writes, for any number of shards.
TEST(Batch, ShardsOfAnyCountAndAMergeGiveTheWholeBatchsBytes) {
  const fs::path d = tempDir("shards");
  const std::string scene = writeScene(d, kShortScene);
  const BatchOptions whole = options(scene, d / "whole", 5, 2);
  ASSERT_TRUE(runBatch(whole).summarised);
  for (int k = 2; k <= 3; ++k) {
    SCOPED_TRACE(k);
    const fs::path out = d / ("k" + std::to_string(k));
    std::vector<std::thread> shards;
    std::vector<BatchResult> results(static_cast<size_t>(k));
    for (int i = 1; i <= k; ++i) {
      shards.emplace_back([&, i] {
        BatchOptions o = options(scene, out, 5, 1);
        o.shard = {i, k};
        results[static_cast<size_t>(i - 1)] = runBatch(o);
      });
    }
    for (auto& t : shards) t.join();
    long long complete = 0;
    for (const BatchResult& r : results) {
      EXPECT_FALSE(r.summarised) << "a shard leaves the summaries to gso merge";
      EXPECT_EQ(r.busy, 0);
      complete += r.complete;
    }
    EXPECT_EQ(complete, 5) << "the shards cover every run once";
    EXPECT_FALSE(fs::exists(out / "summary.json"));
    const BatchResult merged = mergeBatch(readBatchRecord(out.string()));
    EXPECT_EQ(merged.complete, 5);
    expectSameResults(d / "whole", out, 5);
    EXPECT_EQ(readFile(out / "batch.json"), readFile(d / "whole" / "batch.json"));
  }
}

TEST(Batch, MergeNamesTheMissingRunsAndWritesNothing) {
  const fs::path d = tempDir("merge_missing");
  const std::string scene = writeScene(d, kShortScene);
  BatchOptions o = options(scene, d / "out", 5, 2);
  o.seed0 = 10;
  o.shard = {1, 2};  // runs 0, 2, 4
  runBatch(o);
  try {
    mergeBatch(readBatchRecord((d / "out").string()));
    ADD_FAILURE() << "merged an incomplete batch";
  } catch (const IncompleteError& e) {
    EXPECT_EQ(std::string(e.what()), "'" + (d / "out").string() + "': 2 of 5 runs are not done");
    ASSERT_EQ(e.missing().size(), 2u);
    EXPECT_EQ(e.missing()[0].dir, (d / "out" / "run-001").string());
    EXPECT_EQ(e.missing()[0].seed, 11);
    EXPECT_EQ(e.missing()[0].reason, "not run");
    EXPECT_EQ(e.missing()[1].seed, 13);
  }
  EXPECT_FALSE(fs::exists(d / "out" / "summary.json"));
  EXPECT_FALSE(fs::exists(d / "out" / "summary.csv"));
  // A run of other parameters is not part of this batch.
  o.shard = {2, 2};
  runBatch(o);
  nlohmann::json meta = readJson(d / "out" / "run-003" / "meta.json");
  meta["params"]["physics"]["contact"]["friction"] = 0.5;
  std::ofstream(d / "out" / "run-003" / "meta.json") << meta.dump();
  const auto missing = missingRuns(readBatchRecord((d / "out").string()));
  ASSERT_EQ(missing.size(), 1u);
  EXPECT_EQ(missing[0].reason, "its meta.json is from other parameters");
  EXPECT_THAT(userErrorOf([&] { readBatchRecord((d / "nothing").string()); }), HasSubstr("holds no batch"));
}

// A run another process holds is left alone: not removed, not run, and the summaries wait for it.
TEST(Batch, ARunLockedByAnotherProcessIsLeftToIt) {
  const fs::path d = tempDir("locked");
  const std::string scene = writeScene(d, kShortScene);
  const BatchOptions o = options(scene, d / "out", 3, 2);
  fs::create_directories(d / "out" / ".locks");
  fs::create_directories(d / "out" / "run-001");
  std::ofstream(d / "out" / "run-001" / "trace.csv.tmp") << "in flight";
  {
    const FileLock other((d / "out" / ".locks" / "run-001").string());
    ASSERT_TRUE(other.locked());
    const BatchResult r = runBatch(o);
    EXPECT_EQ(r.busy, 1);
    EXPECT_EQ(r.complete, 2);
    EXPECT_FALSE(r.summarised);
    EXPECT_EQ(readFile(d / "out" / "run-001" / "trace.csv.tmp"), "in flight");
    EXPECT_FALSE(fs::exists(d / "out" / "summary.json"));
  }
  const BatchResult r = runBatch(o);
  EXPECT_EQ(r.busy, 0);
  EXPECT_EQ(r.skipped_existing, 2);
  EXPECT_TRUE(r.summarised);
  EXPECT_FALSE(fs::exists(d / "out" / "run-001" / "trace.csv.tmp"));
}

// A shard killed with SIGKILL and started again completes its share; the merge is the whole batch's.
TEST(Batch, AShardKilledAndRerunCompletes) {
  const fs::path d = tempDir("shard_kill");
  const std::string scene = writeScene(d, kMinuteScene);
  BatchOptions o = options(scene, d / "killed", 6, 1);
  o.shard = {2, 2};  // runs 1, 3, 5
  const int status = killBatchPartWay(o, [&] { return fs::exists(d / "killed" / "run-001" / "meta.json"); });
  EXPECT_TRUE(WIFSIGNALED(status)) << "the shard finished before the kill";
  EXPECT_THAT(userErrorOf([&] { mergeBatch(readBatchRecord((d / "killed").string())); }), HasSubstr("are not done"));

  const BatchResult again = runBatch(o);  // the dead process's locks went with it
  EXPECT_EQ(again.busy, 0);
  EXPECT_EQ(again.complete, 3);
  EXPECT_GE(again.skipped_existing, 1);
  o.shard = {1, 2};
  runBatch(o);
  mergeBatch(readBatchRecord((d / "killed").string()));
  runBatch(options(scene, d / "through", 6, 2));
  expectSameResults(d / "killed", d / "through", 6);
}

// A record in a directory without finished runs protects nothing: a corrected command replaces it (after a
// refusal only the run could make, say) instead of being refused as another batch.
TEST(Batch, ARecordWithoutRunsIsReplacedByACorrectedCommand) {
  const fs::path d = tempDir("record_only");
  const std::string scene = writeScene(d, kShortScene);
  BatchOptions first = options(scene, d / "out", 1, 1);
  first.shard = {2, 2};  // owns no run of a one-run batch: only batch.json is written
  runBatch(first);
  ASSERT_TRUE(fs::exists(d / "out" / "batch.json"));
  BatchOptions corrected = options(scene, d / "out", 2, 1);
  corrected.overrides = {"physics.contact.friction=0.8"};
  EXPECT_TRUE(runBatch(corrected).summarised);
  EXPECT_EQ(readJson(d / "out" / "batch.json")["overrides"][0], "physics.contact.friction=0.8");
  EXPECT_THAT(userErrorOf([&] { runBatch(first); }), HasSubstr("holds a different batch")) << "now it has runs";
}

// A complete run whose trace was damaged afterwards (same size, one byte changed; or cut short) is not kept:
// meta.json records the trace's size and hash.
TEST(Batch, ARunWhoseTraceWasDamagedLaterIsRunAgain) {
  const fs::path d = tempDir("damaged");
  const std::string scene = writeScene(d, kShortScene);
  BatchOptions o = options(scene, d / "out", 3, 2);
  runBatch(o);
  const std::string good = readFile(d / "out" / "run-001" / "trace.csv");
  std::string bad = good;
  bad[bad.size() / 2] = bad[bad.size() / 2] == '1' ? '2' : '1';
  std::ofstream(d / "out" / "run-001" / "trace.csv", std::ios::binary) << bad;
  fs::resize_file(d / "out" / "run-002" / "trace.csv", 50);
  EXPECT_THAT(missingRuns(readBatchRecord((d / "out").string()))[0].reason, HasSubstr("another hash"));
  const auto [r, log] = runBatchLogged(o);
  EXPECT_EQ(r.skipped_existing, 1);
  EXPECT_THAT(log, HasSubstr("run-001: its trace.csv has another hash than its meta.json records (damaged?)"));
  EXPECT_THAT(log, HasSubstr("run-002: its trace.csv has another size than its meta.json records (damaged?)"));
  EXPECT_TRUE(readFile(d / "out" / "run-001" / "trace.csv") == good);
  const nlohmann::json meta = readJson(d / "out" / "run-001" / "meta.json");
  EXPECT_EQ(meta["trace"]["bytes"], good.size());
  EXPECT_EQ(meta["trace"]["fnv1a64"], testing_support::fnv1a64(good)) << "the digest of the bytes, as FNV-1a 64";
}

// A run whose meta.json's summary was changed later (a digit lost, as the fuzz test once did it) is run again,
// so that the batch's summaries are the same as a clean batch's.
TEST(Batch, ARunWhoseSummaryWasEditedLaterIsRunAgain) {
  const fs::path d = tempDir("edited");
  const std::string scene = writeScene(d, kShortScene);
  BatchOptions o = options(scene, d / "out", 2, 2);
  runBatch(o);
  const std::string summary = readFile(d / "out" / "summary.csv");
  nlohmann::json meta = readJson(d / "out" / "run-001" / "meta.json");
  meta["summary"]["distance"] = meta["summary"]["distance"].get<double>() * 0.9;
  std::ofstream(d / "out" / "run-001" / "meta.json") << meta.dump(2);
  EXPECT_THAT(missingRuns(readBatchRecord((d / "out").string()))[0].reason,
              HasSubstr("its meta.json's summary has another hash than it records"));
  const auto [r, log] = runBatchLogged(o);
  EXPECT_EQ(r.skipped_existing, 1);
  EXPECT_THAT(log, HasSubstr("run-001: its meta.json's summary has another hash than it records (edited or damaged?)"));
  EXPECT_EQ(readFile(d / "out" / "summary.csv"), summary);
}

// A meta.json that is not JSON any more (cut short, as a full disk leaves one) is named as damaged, by resume and by
// merge, and the run is run again; it was taken for a run never finished, unnamed.
TEST(Batch, ARunWhoseMetaJsonIsDamagedIsNamedAndRunAgain) {
  const fs::path d = tempDir("damaged_meta");
  const std::string scene = writeScene(d, kShortScene);
  BatchOptions o = options(scene, d / "out", 2, 2);
  runBatch(o);
  const std::string summary = readFile(d / "out" / "summary.csv");
  const fs::path meta = d / "out" / "run-001" / "meta.json";
  fs::resize_file(meta, 40);
  const std::string damaged = "run-001: its meta.json is damaged: '" + meta.string() + "' is not valid JSON";
  const std::vector<MissingRun> missing = missingRuns(readBatchRecord((d / "out").string()));
  ASSERT_EQ(missing.size(), 1u);
  EXPECT_THAT(missing[0].dir + ": " + missing[0].reason, HasSubstr(damaged));
  const auto [r, log] = runBatchLogged(o);
  EXPECT_EQ(r.skipped_existing, 1);
  EXPECT_THAT(log, HasSubstr(damaged));
  EXPECT_THAT(log, HasSubstr("; running it again"));
  EXPECT_EQ(readFile(d / "out" / "summary.csv"), summary);
}

// A file where a run's directory goes is refused before any run is run (it was refused after the runs before it, and
// the file was never the user's to lose).
TEST(Batch, AFileWhereARunGoesIsRefusedBeforeAnyRun) {
  const fs::path d = tempDir("file_in_place");
  const std::string scene = writeScene(d, kShortScene);
  fs::create_directories(d / "out");
  std::ofstream(d / "out" / "run-002") << "notes\n";
  const std::string msg = userErrorOf([&] { runBatch(options(scene, d / "out", 3, 1)); });
  EXPECT_THAT(msg, HasSubstr("'" + (d / "out" / "run-002").string() +
                             "' is not a directory, and the batch's run run-002 goes there"));
  EXPECT_FALSE(fs::exists(d / "out" / "run-000"));
  EXPECT_FALSE(fs::exists(d / "out" / "batch.json"));
  EXPECT_EQ(readFile(d / "out" / "run-002"), "notes\n");
  EXPECT_TRUE(runBatch(options(scene, d / "out", 2, 1)).summarised) << "run-002 is not a run of a 2-run batch";
}

// The same batch spelled otherwise (overrides in another order, a duration in other units, the scene by a
// path through a symbolic link) is the same batch: it resumes instead of being refused.
TEST(Batch, TheSameBatchSpelledOtherwiseResumes) {
  const fs::path d = tempDir("spelling");
  const std::string scene = writeScene(d, kShortScene);
  fs::create_directory_symlink(d, d / "link");
  BatchOptions o = options(scene, d / "out", 2, 2);
  o.overrides = {"duration=120", "physics.contact.friction=0.8"};
  runBatch(o);
  BatchOptions again = options((d / "link" / fs::path(scene).filename()).string(), d / "out", 2, 2);
  again.overrides = {"physics.contact.friction=0.80", "duration=2m"};
  EXPECT_EQ(runBatch(again).skipped_existing, 2);
  again.overrides = {"physics.contact.friction=0.8", "duration=1m"};
  EXPECT_THAT(userErrorOf([&] { runBatch(again); }), HasSubstr("override_values was"));
}

}  // namespace
}  // namespace gso::campaign
