#include "store/records.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/file_digest.h"
#include "store/metrics.h"
#include "store/paper_record.h"
#include "support/test_files.h"

namespace gso::store {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
const auto userErrorOf = testing_support::errorOf<UserError>;

RunRecord completeRun() {
  RunRecord r;
  r.scene_name = "fig3_speed";
  r.scene_file = "scenes/fig3_speed.yaml";
  r.seed = 7;
  r.params = {{"seed", 7}, {"physics", {{"dt", 0.0025}}}};
  r.program = Program::current();
  r.started_utc = "2026-12-20T03:00:00Z";
  r.wall_time_s = 1.25;
  r.summary.mean_speed = 1.5;
  r.summary.std_speed = 0.25;
  r.summary.mean_abs_omega_z = 6.2;
  r.summary.std_abs_omega_z = 0.5;
  r.summary.distance = 90.0;
  r.summary.displacement = 12.0;
  r.summary.simulated_time = 60.0;
  r.summary.real_time_factor = 48.0;
  r.summary.physics_steps = 24000;
  r.summary.control_steps = 3000;
  r.summary.airborne_fraction = 0.01;
  r.summary.slip_fraction = 0.5;
  r.summary.mean_slip_power = 0.125;
  r.summary.first_rolling_s = 120.0;
  r.summary.spin_fraction = 0.0625;
  r.summary.max_contact_depth = 0.0375;
  r.summary.mean_solver_sweeps = 6.5;
  r.summary.solver_unconverged_fraction = 0.125;
  r.trace = {"trace.csv", 3000, 123456, "0123456789abcdef"};
  r.summary_fnv1a64 = fnv1a64Of(r.summary.toJson().dump());
  return r;
}

// Every metric is in the table once, in the enum's order, under a name that finds it again; allMetrics() lists
// them all (what gso.metrics() and `gso metrics` print), and every list of metrics draws on it.
TEST(Metrics, TheTableNamesEachMetricOnce) {
  std::set<std::string> names;
  const std::vector<Metric>& all = allMetrics();
  for (size_t i = 0; i < all.size(); ++i) {
    const Metric m = all[i];
    EXPECT_EQ(static_cast<size_t>(m), i) << "in the enum's order";
    const MetricInfo& info = metricInfo(m);
    EXPECT_EQ(info.metric, m);
    EXPECT_TRUE(names.insert(info.name).second) << info.name;
    EXPECT_EQ(metricNamed(info.name), m);
    EXPECT_FALSE(std::string(info.unit).empty()) << info.name;
    EXPECT_FALSE(std::string(info.label).empty()) << info.name;
    EXPECT_FALSE(info.meaning.empty()) << info.name;
  }
  EXPECT_EQ(all.back(), Metric::ReversalIntervalCv) << "the enum's last";
  for (const auto* list : {&runSummaryMetrics(), &batchCsvMetrics(), &batchStatisticMetrics(), &barrelMetrics()}) {
    for (const Metric m : *list) EXPECT_NE(std::find(all.begin(), all.end(), m), all.end()) << metricName(m);
  }
  const std::string listing = metricsTable(false);
  EXPECT_EQ(std::count(listing.begin(), listing.end(), '\n'), static_cast<long>(all.size()));
  EXPECT_FALSE(metricNamed("mean_sped").has_value());
  EXPECT_EQ(metricNames(batchStatisticMetrics()), "mean_speed, mean_abs_omega_z, distance");
  // No name holds a window the parameters may change: the counting window is BarrelRule::counting_s.
  for (const Metric m : barrelMetrics()) EXPECT_THAT(metricName(m), ::testing::Not(HasSubstr("10min_")));
}

// A run's summary is written under exactly the names of the metric table, and read back to the same values.
TEST(Records, ARunSummaryIsTheMetricTablesMetrics) {
  const RunSummary s = completeRun().summary;
  const Json j = s.toJson();
  std::set<std::string> keys, names;
  for (auto it = j.begin(); it != j.end(); ++it) keys.insert(it.key());
  for (const Metric m : runSummaryMetrics()) names.insert(metricName(m));
  EXPECT_EQ(keys, names);
  EXPECT_TRUE(j["physics_steps"].is_number_integer()) << "counts stay integers, so the summary's hash is stable";
  EXPECT_EQ(RunSummary::fromJson(j, "meta.json").toJson(), j);
  for (const Metric m : runSummaryMetrics()) EXPECT_EQ(s.value(m), j[metricName(m)].get<double>()) << metricName(m);
  RunSummary never = s;
  never.first_rolling_s.reset();
  EXPECT_TRUE(never.toJson()["first_rolling_s"].is_null());
  EXPECT_FALSE(RunSummary::fromJson(never.toJson(), "meta.json").first_rolling_s.has_value());
}

// Each record survives its own writer and reader unchanged.
TEST(Records, EveryRecordRoundTrips) {
  const RunRecord run = completeRun();
  EXPECT_EQ(RunRecord::fromJson(run.toJson(), "meta.json").toJson(), run.toJson());
  RunRecord diverged = completeRun();
  diverged.status = RunStatus::Diverged;
  diverged.error = "diverged: |v| = inf at t = 3 s";
  diverged.time = 3.0;
  diverged.quantity = "velocity";
  const Json dj = diverged.toJson();
  EXPECT_EQ(dj["status"], "diverged");
  EXPECT_FALSE(dj.contains("summary"));
  EXPECT_EQ(RunRecord::fromJson(dj, "error.json").toJson(), dj);

  BatchRecord batch;
  batch.scene_file = "/s/fig3_speed.yaml";
  batch.overrides = {"duration=20s"};
  batch.override_values = std::map<std::string, std::string>{{"duration", "20.0"}};
  batch.runs = 4;
  batch.seed0 = 10;
  batch.params = run.params;
  EXPECT_EQ(BatchRecord::fromJson(batch.toJson(), "batch.json").toJson(), batch.toJson());

  BatchSummary summary;
  summary.scene_file = batch.scene_file;
  summary.overrides = batch.overrides;
  summary.runs = 4;
  summary.complete = 3;
  summary.failed = 1;
  summary.failures = {{2, 12, "diverged"}};
  for (const Metric m : batchStatisticMetrics()) summary.statistics[m] = Statistic::of({1.0, 2.0, 4.0});
  summary.statistics[Metric::Distance] = Statistic::of({1.0});
  const Json sj = summary.toJson();
  EXPECT_TRUE(sj["statistics"]["distance"]["std"].is_null()) << "no std of one run";
  EXPECT_EQ(BatchSummary::fromJson(sj, "summary.json").toJson(), sj);

  SweepRecord sweep;
  sweep.scene_file = batch.scene_file;
  sweep.override_values = {{"duration", "20.0"}};
  sweep.overrides = batch.overrides;
  sweep.grid = {{"reward.scale", {"1.5", "3"}}};
  sweep.runs = 2;
  sweep.cells = {{"reward.scale=1.5", {{"reward.scale", "1.5"}}}, {"reward.scale=3", {{"reward.scale", "3"}}}};
  EXPECT_EQ(SweepRecord::fromJson(sweep.toJson(), "sweep.json").toJson(), sweep.toJson());
}

// The reproduction's summary survives its writer and reader, a NaN (written as null) included.
TEST(Records, ThePapersSummaryRoundTrips) {
  PaperSummary s;
  s.program = Program::current();
  s.command = "gso reproduce --out outputs/paper";
  s.scale = {20, 3600.0, 1200.0, false};
  s.scenes = {"fig3_speed.yaml", "sphere_unguided.yaml", "fig2_barrel.yaml"};
  s.failures = {{3, 3, "diverged at t = 5 s"}};
  ClaimResult c;
  c.guided = {2, 4.0, 1.0, {3.0, 5.0}};
  c.unguided = {2, 1.0, 0.5, {0.5, 1.5}};
  c.ratio = 4.0;
  c.welch_t = 3.5;
  c.welch_df = 1.2;
  c.p_value = std::nan("");
  c.hedges_g = 2.0;
  c.hedges_g_ci95 = {1.0, 3.0};
  c.pass = false;
  c.metric = "mean speed |v| [m/s] per run";
  c.claim = "guided runs about twice as fast";
  c.paper_ratio = "about 2";
  c.paper_spinning = "rarely";
  c.guided.spin_fraction = 0.25;
  c.min_ratio = 1.8;
  c.max_p = 0.01;
  s.claims["fig3"] = c;
  s.fig2.window_s = {29.28, 89.28};
  s.fig2.window_rule = "centred";
  s.fig2.sustained_reversals_s = {59.28, 76.76};
  s.fig2.counting_s = 600.0;
  s.fig2.velocity_reversals = 12;
  s.runs["fig3_speed"] = {{0, 0, 4.5, 0.5, "fig3_speed/run-000/meta.json"}};
  s.videos["speed_guided"] = {"videos/speed_guided.mp4", "videos/speed_guided-run-007", {1794.0, 1806.0}, "run 7"};
  const Json j = Json::parse(s.toJson().dump());  // as the file holds it: the NaN as null
  EXPECT_TRUE(j["fig3"]["p_value"].is_null());
  const PaperSummary back = PaperSummary::fromJson(j, "summary.json", {"fig3"});
  EXPECT_TRUE(std::isnan(back.claims.at("fig3").p_value));
  EXPECT_EQ(back.toJson().dump(), j.dump());
  EXPECT_THAT(userErrorOf([&] {
                PaperSummary::fromJson(j, "summary.json", {"fig3", "fig4"});
              }),
              HasSubstr("summary.json: the reproduction's summary has no object 'fig4'"));
}

// What a batch or sweep says when a directory holds another: each field that differs, by name.
TEST(Records, DifferencesNameTheFieldsThatDiffer) {
  BatchRecord a;
  a.scene_file = "/s/a.yaml";
  a.overrides = {"duration=300"};
  a.override_values = std::map<std::string, std::string>{{"duration", "300.0"}};
  a.runs = 2;
  BatchRecord b = a;
  b.overrides = {"duration=5m"};
  EXPECT_TRUE(a.differencesFrom(b).empty()) << "two spellings of one value are one batch";
  b.runs = 3;
  b.override_values = std::map<std::string, std::string>{{"duration", "600.0"}};
  EXPECT_THAT(a.differencesFrom(b), ::testing::ElementsAre("override_values was {\"duration\":\"300.0\"}, now "
                                                           "{\"duration\":\"600.0\"}",
                                                           "runs was 2, now 3"));
  BatchRecord old = a;
  old.override_values.reset();  // a record of an older gso: its overrides as typed
  EXPECT_THAT(old.differencesFrom(b),
              ::testing::ElementsAre("overrides was [\"duration=300\"], now [\"duration=5m\"]", "runs was 2, now 3"));
}

// A misspelt or mistyped field is refused with the file and the field; nothing is read as a default.
TEST(Records, AMisspeltFieldIsRefusedByName) {
  Json j = completeRun().toJson();
  j["summary"]["mean_sped"] = j["summary"]["mean_speed"];
  j["summary"].erase("mean_speed");
  EXPECT_EQ(userErrorOf([&] { RunRecord::fromJson(j, "run-000/meta.json"); }),
            "run-000/meta.json: the summary has no number 'mean_speed'");
  j = completeRun().toJson();
  j["status"] = "done";
  EXPECT_THAT(userErrorOf([&] { RunRecord::fromJson(j, "m.json"); }), HasSubstr("status 'done'"));
  Json b = BatchSummary{}.toJson();
  b["format"] = "gso-batch-1";
  EXPECT_THAT(
      userErrorOf([&] { BatchSummary::fromJson(b, "summary.json"); }),
      HasSubstr("summary.json: the batch summary has format \"gso-batch-1\", expected \"gso-batch-summary-2\""));
  Json s = SweepRecord{}.toJson();
  s["grid"] = Json::array({{{"key", "a"}, {"values", {1, 2}}}});
  EXPECT_THAT(userErrorOf([&] { SweepRecord::fromJson(s, "sweep.json"); }),
              HasSubstr("sweep.json: a grid axis has no list of strings 'values'"));
}

// The one completeness check: complete only with the same parameters, the summary's hash and the trace's size
// and hash; failed only with the same parameters; anything else missing, with why.
TEST(Records, ARunIsCompleteOnlyWithItsParametersAndItsTrace) {
  const fs::path d = testing_support::freshDir("gso_records_", "check");
  RunRecord r = completeRun();
  EXPECT_EQ(checkRun(d / "run-000", r.params).reason, "not run");
  fs::create_directories(d / "run-000");
  EXPECT_EQ(checkRun(d / "run-000", r.params).reason, "not finished (no meta.json or error.json)");
  const std::string trace = "t,x0\n0,1\n";
  std::ofstream(d / "run-000" / "trace.csv", std::ios::binary) << trace;
  r.trace = {"trace.csv", 1, trace.size(), fnv1a64Of(trace)};
  std::ofstream(d / "run-000" / "meta.json") << r.toJson().dump(2);
  RunCheck c = checkRun(d / "run-000", r.params);
  EXPECT_EQ(c.state, RunCheck::State::Complete) << c.reason;
  ASSERT_TRUE(c.record.has_value());
  EXPECT_EQ(c.record->summary.mean_speed, 1.5);
  Json other = r.params;
  other["seed"] = 8;
  c = checkRun(d / "run-000", other);
  EXPECT_EQ(c.state, RunCheck::State::Missing);
  EXPECT_TRUE(c.had_complete_record);
  EXPECT_EQ(c.reason, "its meta.json is from other parameters");
  std::ofstream(d / "run-000" / "trace.csv", std::ios::binary) << "t,x0\n0,2\n";
  EXPECT_THAT(checkRun(d / "run-000", r.params).reason, HasSubstr("trace.csv has another hash"));
  fs::remove(d / "run-000" / "meta.json");
  RunRecord failed = completeRun();
  failed.status = RunStatus::Diverged;
  failed.error = "diverged";
  std::ofstream(d / "run-000" / "error.json") << failed.toJson().dump(2);
  EXPECT_EQ(checkRun(d / "run-000", r.params).state, RunCheck::State::Failed);
  EXPECT_EQ(checkRun(d / "run-000", other).reason, "its error.json is from other parameters");
}

}  // namespace
}  // namespace gso::store
