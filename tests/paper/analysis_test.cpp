#include "paper/analysis.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "paper/experiments.h"
#include "paper/report.h"
#include "store/metrics.h"
#include "store/records.h"
#include "support/test_files.h"

namespace gso::paper {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Not;
const auto userErrorOf = testing_support::errorOf<UserError>;

const auto errorOf = testing_support::errorOf<UserError>;

void writeMeta(const fs::path& dir, double dt, long long control_interval, long long trace_every) {
  const nlohmann::json meta = {{"status", "complete"},
                               {"params",
                                {{"physics", {{"dt", dt}, {"control_interval", control_interval}}},
                                 {"output", {{"trace_every", trace_every}}}}}};
  std::ofstream(dir / "meta.json") << meta.dump(2);
}

// A made-up Barrel run: upright (the identity orientation, so the roll rate is omega_z), rolling at 2 rad/s
// in a direction that flips at each of `flips`; phi grows at 0.03 rad/s; phi_residual is 0.3, inf in the
// first row (C = 0 before the controller's first step). Rows are `row_s` apart from t = 0 to `duration`.
fs::path writeBarrelRun(const std::string& name, double dt, long long control_interval, long long trace_every,
                        double duration, const std::vector<double>& flips) {
  const fs::path dir = gso::testing_support::freshDir("gso_analysis_", name);
  writeMeta(dir, dt, control_interval, trace_every);
  const double row_s = dt * static_cast<double>(control_interval * trace_every);
  std::ofstream csv(dir / "trace.csv");
  csv << "t,omega_x,omega_y,omega_z,quat_w,quat_x,quat_y,quat_z,phi,phi_residual\n";
  const long long rows = std::llround(duration / row_s) + 1;
  for (long long k = 0; k < rows; ++k) {
    const double t = static_cast<double>(k) * row_s;
    double roll = 2.0;
    for (const double f : flips) roll = t >= f ? -roll : roll;
    csv << fmt::format("{},0,0,{},1,0,0,0,{},{}\n", t, roll, 0.03 * t, k == 0 ? "inf" : "0.3");
  }
  return dir;
}

struct Rate {
  const char* name;
  double dt;
  long long control_interval, trace_every;
  size_t half_rows;  // of the 1-s running mean
};

TEST(Analysis, FindsTheBarrelsReversalsAtTheirTimesAtAnyRowRate) {
  const std::vector<double> flips{40.0, 100.3, 170.0};
  for (const Rate& r : {Rate{"50_rows_per_s", 0.01, 2, 1, 25}, Rate{"5_rows_per_s", 0.01, 2, 10, 3},
                        Rate{"2_rows_per_s", 0.005, 4, 25, 1}}) {
    SCOPED_TRACE(r.name);
    const fs::path dir = writeBarrelRun(r.name, r.dt, r.control_interval, r.trace_every, 240.0, flips);
    const BarrelAnalysis a = analyseBarrelRun(dir.string());
    EXPECT_EQ(a.smoothing_half_rows, r.half_rows);
    ASSERT_EQ(a.reversal_times.size(), 3u);
    for (size_t i = 0; i < flips.size(); ++i) {
      // Detected once the 1-s mean has passed 1 rad/s with the new sign: within half the window plus one row
      // after the flip. A window of 25 rows at any rate would be 2.5 s (5 rows/s) or 6 s (2 rows/s) late.
      EXPECT_GE(a.reversal_times[i], flips[i]);
      EXPECT_LE(a.reversal_times[i], flips[i] + 0.5 + a.timing.rowInterval());
    }
    EXPECT_EQ(a.reversals_counted, 3);
    EXPECT_EQ(a.first_reversal_s, a.reversal_times[0]);
    // Each flip is between two phases of 2 rad/s lasting tens of seconds: sustained, and the window is
    // centred on the first, where the smoothed rate takes the new sign (within half the mean's span).
    ASSERT_EQ(a.sustained_reversal_times.size(), 3u);
    for (size_t i = 0; i < flips.size(); ++i)
      EXPECT_NEAR(a.sustained_reversal_times[i], flips[i], 0.5 + a.timing.rowInterval());
    EXPECT_DOUBLE_EQ(a.window_start_s, a.sustained_reversal_times[0] - 30.0);
    EXPECT_DOUBLE_EQ(a.window_end_s, a.sustained_reversal_times[0] + 30.0);
    EXPECT_THAT(a.window_rule, HasSubstr("centred on the first sustained reversal"));
    EXPECT_TRUE(a.window_holds_sustained_reversal);
    EXPECT_DOUBLE_EQ(a.first_sustained_rolling_s, 0.0);
    EXPECT_NEAR(a.sustained_reversal_rate, 3 * 600.0 / 240.0, 1e-9);
    EXPECT_NEAR(a.phi_range, 0.03 * 240.0, 1e-9);
    EXPECT_TRUE(a.phi_full_turn);
    EXPECT_EQ(a.residual_median, 0.3) << "the inf of the first row is a value like any other";
    ASSERT_EQ(a.roll_smooth.size(), static_cast<size_t>(std::llround(240.0 / a.timing.rowInterval())) + 1);
  }
}

// phi_residual is NaN while C has no rotational part; a run whose every row is NaN has no residual median (NaN, not
// 0, which would mean a perfect rotation), and an even count's median is the mean of the two middle values.
TEST(Analysis, TheResidualMedianIsNaNWithoutResidualsAndTheMiddleOfAnEvenCount) {
  BarrelTrace trace;
  for (int k = 0; k < 4; ++k) {
    trace.t.push_back(0.02 * k);
    for (auto* column :
         {&trace.omega_x, &trace.omega_y, &trace.omega_z, &trace.quat_x, &trace.quat_y, &trace.quat_z, &trace.phi})
      column->push_back(0.0);
    trace.quat_w.push_back(1.0);
    trace.phi_residual.push_back(std::nan(""));
  }
  const TraceTiming timing;  // 0.02 s a row
  EXPECT_TRUE(std::isnan(analyseBarrel(trace, timing).residual_median));
  trace.phi_residual = {0.4, 0.1, 0.3, 0.2};
  EXPECT_DOUBLE_EQ(analyseBarrel(trace, timing).residual_median, 0.25);
}

// A made-up roll rate, sampled at 5 rows per second, as phases of (end time, rate).
std::vector<double> piecewise(const std::vector<std::pair<double, double>>& pieces, std::vector<double>& t) {
  std::vector<double> v;
  t.clear();
  for (int k = 0; 0.2 * k <= pieces.back().first + 1e-9; ++k) {
    const double x = 0.2 * k;
    t.push_back(x);
    double rate = 0;
    for (const auto& [end, r] : pieces) {
      if (x <= end) {
        rate = r;
        break;
      }
    }
    v.push_back(rate);
  }
  return v;
}

// Sustained rolling is rolling beyond the rate for the hold time; a reversal between two such phases in
// opposite directions counts when the second starts within the gap; short or weak phases never count.
TEST(Analysis, SustainedReversalsNeedLongPhasesInOppositeDirectionsCloseTogether) {
  BarrelRule rule;                 // 2 rad/s, 10 s, 60 s
  const double kRow = 0.2 + 1e-9;  // a boundary row may fall on either side
  std::vector<double> t;
  const std::vector<double> roll = piecewise({{30, 0.5},    // slow: no rolling
                                              {50, 3.0},    // 20 s forward: a phase from 30.2 s
                                              {70, 0.0},    // stopped for 20 s
                                              {85, -2.5},   // 15 s back: a phase, and a sustained reversal
                                              {90, 2.5},    // 5 s forward: too short
                                              {100, -2.5},  // 9.8 s back: too short
                                              {200, 1.5},   // rolling, but slower than the rate
                                              {215, 3.0}},  // forward, 115 s after: too far for a reversal
                                             t);
  const std::vector<RollingPhase> phases = rollingPhases(t, roll, rule);
  ASSERT_EQ(phases.size(), 3u);
  EXPECT_NEAR(phases[0].start_s, 30.2, kRow);
  EXPECT_NEAR(phases[0].end_s, 50.0, kRow);
  EXPECT_EQ(phases[0].sign, 1);
  EXPECT_EQ(phases[1].sign, -1);
  EXPECT_NEAR(phases[1].start_s, 70.2, kRow);
  EXPECT_NEAR(phases[1].end_s, 85.0, kRow);
  EXPECT_EQ(phases[2].sign, 1);
  EXPECT_NEAR(phases[2].start_s, 200.2, kRow);
  const std::vector<double> reversals = sustainedReversals(t, roll, phases, rule);
  ASSERT_EQ(reversals.size(), 1u) << "forward 30-50 s, back from 70 s; the last phase starts 115 s later";
  EXPECT_NEAR(reversals[0], 70.2, kRow) << "the first row with the new direction's sign";
  rule.sustained_gap_s = 10.0;
  EXPECT_TRUE(sustainedReversals(t, roll, phases, rule).empty()) << "20 s stopped is longer than a 10-s gap";
}

TEST(Analysis, CountsReversalsUpToTheCountingTimeAndDropsShortWobbles) {
  const fs::path dir = writeBarrelRun("counting", 0.01, 2, 1, 240.0, {40.0, 100.3, 170.0});
  BarrelRule rule;
  rule.counting_s = 120.0;
  EXPECT_EQ(analyseBarrelRun(dir.string(), rule).reversals_counted, 2);
  // Two flips 0.2 s apart: the 1-s mean never leaves +2 rad/s by more than 0.8, so no reversal.
  const fs::path wobble = writeBarrelRun("wobble", 0.01, 2, 1, 120.0, {50.0, 50.2});
  EXPECT_TRUE(analyseBarrelRun(wobble.string()).reversal_times.empty());
  const BarrelAnalysis a = analyseBarrelRun(wobble.string());
  EXPECT_EQ(a.first_reversal_s, -1.0);
  EXPECT_DOUBLE_EQ(a.window_start_s, 60.0) << "without a reversal: 100-160 s, moved inside the 120-s run";
  EXPECT_DOUBLE_EQ(a.window_end_s, 120.0);
  EXPECT_FALSE(a.window_holds_sustained_reversal);
}

TEST(Analysis, RollRateIsAboutTheBarrelsOwnAxis) {
  BarrelTrace b;
  const double c = std::sqrt(0.5);
  // Identity, then 90 degrees about world x: the body z axis then points along world -y.
  b.t = {0.0, 1.0};
  b.quat_w = {1.0, c};
  b.quat_x = {0.0, c};
  b.quat_y = {0.0, 0.0};
  b.quat_z = {0.0, 0.0};
  b.omega_x = {0.5, 0.5};
  b.omega_y = {2.0, 2.0};
  b.omega_z = {3.0, 3.0};
  const std::vector<double> roll = barrelRollRate(b);
  EXPECT_NEAR(roll[0], 3.0, 1e-12);
  EXPECT_NEAR(roll[1], -2.0, 1e-12);
}

TEST(Analysis, RunningMeanShrinksAtTheEnds) {
  EXPECT_EQ(runningMean({1, 2, 3, 4, 5}, 1), (std::vector<double>{1.5, 2, 3, 4, 4.5}));
  EXPECT_EQ(runningMean({1, 2, 3}, 0), (std::vector<double>{1, 2, 3}));
}

TEST(Analysis, RefusesATraceThatDoesNotMatchItsMetadata) {
  const fs::path dir = writeBarrelRun("mismatch", 0.01, 2, 5, 20.0, {});
  writeMeta(dir, 0.01, 2, 1);
  EXPECT_EQ(errorOf([&] { analyseBarrelRun(dir.string()); }),
            (dir / "trace.csv").string() +
                ": rows are 0.1 s apart, but meta.json's params give 0.02 s (physics.dt x physics.control_interval "
                "x output.trace_every)");
  std::ofstream(dir / "meta.json") << R"({"status": "complete", "params": {"physics": {"dt": 0.01}}})";
  EXPECT_EQ(errorOf([&] { readTraceTiming(dir.string()); }),
            (dir / "meta.json").string() + ": params has no number 'physics.control_interval'");
}

// A batch's summary.json and its runs' meta.json, written through the records gso writes them with.
void writeSummary(const fs::path& batch, long long runs, std::vector<store::RunFailure> failures = {}) {
  store::BatchSummary s;
  s.scene_file = "/scenes/test.yaml";
  s.runs = runs;
  s.failed = static_cast<long long>(failures.size());
  s.complete = runs - s.failed;
  s.failures = std::move(failures);
  for (const store::Metric m : store::batchStatisticMetrics()) s.statistics[m] = store::Statistic::of({});
  std::ofstream(batch / "summary.json") << s.toJson().dump(2);
}

void writeRun(const fs::path& batch, const std::string& run, double speed, double omega) {
  fs::create_directories(batch / run);
  store::RunRecord r;
  r.scene_name = "test";
  r.seed = std::stoll(run.substr(run.find('-') + 1));
  r.program = store::Program::current();
  r.summary.mean_speed = speed;
  r.summary.std_speed = 0.1;
  r.summary.mean_abs_omega_z = omega;
  r.summary.std_abs_omega_z = 0.2;
  std::ofstream(batch / run / "meta.json") << r.toJson().dump(2);
}

TEST(Analysis, CollectsAGroupAndComparesItWithAnother) {
  const fs::path guided = gso::testing_support::freshDir("gso_analysis_", "guided");
  writeSummary(guided, 3, {{1, 1, "diverged at t = 3 s"}});
  writeRun(guided, "run-000", 2.0, 1.0);
  fs::create_directories(guided / "run-001");
  writeRun(guided, "run-002", 4.0, 3.0);
  const GroupRuns g = collectGroup(guided.string());
  EXPECT_EQ(g.runs, 3);
  EXPECT_EQ(g.index, (std::vector<long long>{0, 2}));
  EXPECT_EQ(g.mean_speed, (std::vector<double>{2.0, 4.0}));
  EXPECT_EQ(runMeans(g, Metric::MeanAbsOmegaZ), (std::vector<double>{1.0, 3.0}));
  EXPECT_EQ(runStds(g, Metric::MeanAbsOmegaZ), (std::vector<double>{0.2, 0.2}));
  ASSERT_EQ(g.failures.size(), 1u);
  EXPECT_EQ(g.failures[0].run, 1);
  EXPECT_EQ(g.failures[0].error, "diverged at t = 3 s");
  EXPECT_EQ(typicalRun(g, Metric::MeanSpeed), 2) << "the upper median of two";

  const fs::path unguided = gso::testing_support::freshDir("gso_analysis_", "unguided");
  writeSummary(unguided, 2);
  writeRun(unguided, "run-000", 1.0, 0.5);
  writeRun(unguided, "run-001", 1.2, 0.5);
  const GroupRuns u = collectGroup(unguided.string());
  const GroupComparison c = compareGroups(g, u, Metric::MeanSpeed, 2.0, 1.0);
  EXPECT_EQ(c.guided, g.mean_speed);
  EXPECT_EQ(c.unguided, u.mean_speed);
  EXPECT_DOUBLE_EQ(c.stats.ratio, 3.0 / 1.1);
  EXPECT_TRUE(c.pass);
  EXPECT_FALSE(compareGroups(g, u, Metric::MeanSpeed, 3.0, 1.0).pass) << "ratio 2.7 < 3";
  EXPECT_FALSE(compareGroups(g, u, Metric::MeanSpeed, 2.0, 0.01).pass) << "two runs are not significant";

  nlohmann::json meta = nlohmann::json::parse(std::ifstream(unguided / "run-001" / "meta.json"));
  meta["summary"].erase("std_speed");
  std::ofstream(unguided / "run-001" / "meta.json") << meta.dump();
  EXPECT_EQ(errorOf([&] { collectGroup(unguided.string()); }),
            (unguided / "run-001" / "meta.json").string() + ": the summary has no number 'std_speed'");
}

// A claim's criterion lives in the table of experiments alone: changed there, it changes the check and what the
// report says was checked.
TEST(Analysis, AClaimsCriterionChangesTheCheckAndTheReportTogether) {
  const fs::path guided = gso::testing_support::freshDir("gso_analysis_", "claim_guided");
  const fs::path unguided = gso::testing_support::freshDir("gso_analysis_", "claim_unguided");
  writeSummary(guided, 3);
  writeSummary(unguided, 3);
  for (int i = 0; i < 3; ++i) {
    writeRun(guided, "run-00" + std::to_string(i), 3.0 + 0.2 * i, 1.0);
    writeRun(unguided, "run-00" + std::to_string(i), 1.0 + 0.1 * i, 1.0);
  }
  const GroupRuns g = collectGroup(guided.string()), u = collectGroup(unguided.string());
  SphereClaim claim = sphereClaims()[0];
  store::PaperSummary s;
  s.claims["fig4"] = checkClaim(sphereClaims()[1], g, u);
  claim.min_ratio = 2.5;
  claim.max_p = 0.5;
  s.claims["fig3"] = checkClaim(claim, g, u);
  EXPECT_TRUE(s.claims["fig3"].pass) << "ratio " << s.claims["fig3"].ratio;
  EXPECT_THAT(reportMarkdown(s), HasSubstr("criterion: ratio ≥ 2.5 and p < 0.5"));
  claim.min_ratio = 4.0;
  s.claims["fig3"] = checkClaim(claim, g, u);
  EXPECT_FALSE(s.claims["fig3"].pass) << "ratio " << s.claims["fig3"].ratio << " < 4";
  EXPECT_THAT(reportMarkdown(s), HasSubstr("criterion: ratio ≥ 4 and p < 0.5"));
  EXPECT_THAT(reportMarkdown(s), Not(HasSubstr("ratio ≥ 2.5")));
  EXPECT_EQ(s.claims["fig3"].claim, sphereClaims()[0].claim);
}

// gso figure on summaries that are truncated, empty, wrongly typed or absurd: a message naming the file and the
// field, never a crash or hang.
TEST(JsonFile, AGroupsSummaryIsCheckedFieldByField) {
  const fs::path d = gso::testing_support::freshDir("gso_json_", "group");
  writeSummary(d, 2);
  const nlohmann::json good = nlohmann::json::parse(std::ifstream(d / "summary.json"));
  auto with = [&](const char* key, const nlohmann::json& value) {
    nlohmann::json j = good;
    if (value.is_discarded()) {
      j.erase(key);
    } else {
      j[key] = value;
    }
    return j.dump();
  };
  const nlohmann::json gone(nlohmann::json::value_t::discarded);
  for (const auto& [text, message] : std::vector<std::pair<std::string, std::string>>{
           {with("runs", 1e15), "the batch summary has no integer 'runs'"},
           {with("runs", 1000000000000000), "number of runs outside 1 to 1000000 in 'runs'"},
           {with("runs", "4"), "the batch summary has no integer 'runs'"},
           {with("runs", gone), "the batch summary has no integer 'runs'"},
           {with("failures", nlohmann::json::parse(R"([{"run": "x"}])")), "a failure has no integer 'run'"},
           {with("statistics", nlohmann::json::object()), "the statistics has no object 'mean_speed'"},
           {with("format", "gso-batch-summary-1"), "has format \"gso-batch-summary-1\", expected"},
           {"{\"runs\": 2", "is not valid JSON"},
       }) {
    std::ofstream(d / "summary.json") << text;
    EXPECT_THAT(userErrorOf([&] { collectGroup(d.string()); }),
                AllOf(HasSubstr((d / "summary.json").string()), HasSubstr(message)))
        << text;
  }
  writeSummary(d, 2);
  writeRun(d, "run-000", 1.0, 1.0);
  nlohmann::json meta = nlohmann::json::parse(std::ifstream(d / "run-000" / "meta.json"));
  meta["summary"]["mean_speed"] = "fast";
  std::ofstream(d / "run-000" / "meta.json") << meta.dump();
  EXPECT_THAT(userErrorOf([&] { collectGroup(d.string()); }), HasSubstr("the summary has no number 'mean_speed'"));
  const GroupRuns none = [&] {
    fs::remove(d / "run-000" / "meta.json");
    return collectGroup(d.string());
  }();
  EXPECT_EQ(none.missing, 2);
}

}  // namespace
}  // namespace gso::paper
