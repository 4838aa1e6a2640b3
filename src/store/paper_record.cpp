#include "store/paper_record.h"

#include "store/fields.h"
#include "store/metrics.h"

namespace gso::store {

namespace fs = std::filesystem;

namespace {

Json pair(const std::array<double, 2>& a) { return Json::array({a[0], a[1]}); }

std::array<double, 2> readPair(const Fields& f, const char* key) {
  const Json& v = f.array(key);
  if (v.size() != 2) f.fail("has no pair of numbers", key);
  std::array<double, 2> out{};
  for (size_t i = 0; i < 2; ++i) {
    if (v[i].is_null()) {
      out[i] = std::nan("");
    } else if (v[i].is_number()) {
      out[i] = v[i].get<double>();
    } else {
      f.fail("has no pair of numbers", key);
    }
  }
  return out;
}

std::vector<double> readNumbers(const Fields& f, const char* key) {
  std::vector<double> out;
  for (const Json& e : f.array(key)) {
    if (!e.is_number() && !e.is_null()) f.fail("has no list of numbers", key);
    out.push_back(e.is_null() ? std::nan("") : e.get<double>());
  }
  return out;
}

Json groupJson(const GroupStatistics& g) {
  return {{"n", g.n},
          {"mean", g.mean},
          {"std", g.std},
          {"runs", g.runs},
          {metricName(Metric::SpinFraction), g.spin_fraction}};
}

GroupStatistics readGroup(const Json& j, const fs::path& file, const std::string& where) {
  const Fields f(j, file, where);
  // A summary of a gso before the spin fraction was measured has none.
  return {f.integer("n"), f.numberOrNaN("mean"), f.numberOrNaN("std"), readNumbers(f, "runs"),
          f.has(metricName(Metric::SpinFraction)) ? f.number(metricName(Metric::SpinFraction)) : std::nan("")};
}

Json claimJson(const ClaimResult& c) {
  return {{"guided", groupJson(c.guided)},
          {"unguided", groupJson(c.unguided)},
          {"ratio", c.ratio},
          {"welch_t", c.welch_t},
          {"welch_df", c.welch_df},
          {"p_value", c.p_value},
          {"hedges_g", c.hedges_g},
          {"hedges_g_ci95", pair(c.hedges_g_ci95)},
          {"pass", c.pass},
          {"metric", c.metric},
          {"claim", c.claim},
          {"paper_ratio", c.paper_ratio},
          {"paper_spinning", c.paper_spinning},
          {"criterion", {{"min_ratio", c.min_ratio}, {"max_p", c.max_p}}}};
}

ClaimResult readClaim(const Json& j, const fs::path& file, const std::string& key) {
  const Fields f(j, file, "the claim '" + key + "'");
  ClaimResult c;
  c.guided = readGroup(f.object("guided"), file, "the guided group of '" + key + "'");
  c.unguided = readGroup(f.object("unguided"), file, "the unguided group of '" + key + "'");
  c.ratio = f.numberOrNaN("ratio");
  c.welch_t = f.numberOrNaN("welch_t");
  c.welch_df = f.numberOrNaN("welch_df");
  c.p_value = f.numberOrNaN("p_value");
  c.hedges_g = f.numberOrNaN("hedges_g");
  c.hedges_g_ci95 = readPair(f, "hedges_g_ci95");
  c.pass = f.boolean("pass");
  c.metric = f.string("metric");
  c.claim = f.string("claim");
  c.paper_ratio = f.string("paper_ratio");
  // Absent in the summary of a gso before the spin fraction was measured.
  c.paper_spinning = f.has("paper_spinning") ? f.string("paper_spinning") : "";
  const Fields crit(f.object("criterion"), file, "the criterion of '" + key + "'");
  c.min_ratio = crit.number("min_ratio");
  c.max_p = crit.number("max_p");
  return c;
}

Json barrelJson(const BarrelResult& b) {
  return {{"window_s", pair(b.window_s)},
          {"window_rule", b.window_rule},
          {"window_holds_sustained_reversal", b.window_holds_sustained_reversal},
          {metricName(Metric::FirstSustainedRolling), b.first_sustained_rolling_s},
          {"sustained_reversals_s", b.sustained_reversals_s},
          {metricName(Metric::SustainedReversalRate), b.sustained_reversal_rate},
          {"first_reversal_s", b.first_reversal_s},
          {"counting_s", b.counting_s},
          {"velocity_reversals", b.velocity_reversals},
          {metricName(Metric::PhiRange), b.phi_range},
          {"phi_full_turn", b.phi_full_turn},
          {metricName(Metric::PhiResidualMedian), b.phi_residual_median}};
}

BarrelResult readBarrel(const Json& j, const fs::path& file) {
  const Fields f(j, file, "the Barrel's result 'fig2'");
  BarrelResult b;
  b.window_s = readPair(f, "window_s");
  b.window_rule = f.string("window_rule");
  b.window_holds_sustained_reversal = f.boolean("window_holds_sustained_reversal");
  b.first_sustained_rolling_s = f.number(metricName(Metric::FirstSustainedRolling));
  b.sustained_reversals_s = readNumbers(f, "sustained_reversals_s");
  b.sustained_reversal_rate = f.number(metricName(Metric::SustainedReversalRate));
  b.first_reversal_s = f.number("first_reversal_s");
  b.counting_s = f.number("counting_s");
  b.velocity_reversals = f.integer("velocity_reversals");
  b.phi_range = f.number(metricName(Metric::PhiRange));
  b.phi_full_turn = f.boolean("phi_full_turn");
  b.phi_residual_median = f.numberOrNaN(metricName(Metric::PhiResidualMedian));
  return b;
}

}  // namespace

Json PaperSummary::toJson() const {
  Json j = {{"format", kFormat},
            {"program", program.toJson()},
            {"command", command},
            {"scale",
             {{"runs", scale.runs},
              {"duration_s", scale.duration_s},
              {"barrel_duration_s", scale.barrel_duration_s},
              {"quick", scale.quick}}},
            {"scenes", scenes}};
  j["failures"] = Json::array();
  for (const RunFailure& f : failures) j["failures"].push_back({{"run", f.run}, {"seed", f.seed}, {"error", f.error}});
  for (const auto& [key, c] : claims) j[key] = claimJson(c);
  j["fig2"] = barrelJson(fig2);
  j["runs"] = Json::object();
  for (const auto& [group, rows] : runs) {
    Json list = Json::array();
    for (const RunRow& r : rows) {
      list.push_back({{"run", r.run},
                      {"seed", r.seed},
                      {metricName(Metric::MeanSpeed), r.mean_speed},
                      {metricName(Metric::MeanAbsOmegaZ), r.mean_abs_omega_z},
                      {"meta", r.meta}});
    }
    j["runs"][group] = list;
  }
  j["videos"] = Json::object();
  for (const auto& [name, v] : videos) {
    j["videos"][name] = {{"file", v.file}, {"run_dir", v.run_dir}, {"window_s", pair(v.window_s)}, {"what", v.what}};
  }
  return j;
}

PaperSummary PaperSummary::fromJson(const Json& j, const fs::path& file, const std::vector<std::string>& claim_keys) {
  const Fields f(j, file, "the reproduction's summary");
  f.format(kFormat);
  PaperSummary s;
  s.program = Program::fromJson(f.object("program"), file);
  s.command = f.string("command");
  const Fields scale(f.object("scale"), file, "the scale");
  s.scale.runs = scale.integer("runs");
  s.scale.duration_s = scale.number("duration_s");
  s.scale.barrel_duration_s = scale.number("barrel_duration_s");
  s.scale.quick = scale.boolean("quick");
  s.scenes = f.strings("scenes");
  for (const Json& e : f.array("failures")) {
    const Fields ff(e, file, "a failure");
    s.failures.push_back({ff.integer("run"), ff.integer("seed"), ff.string("error")});
  }
  for (const std::string& key : claim_keys) s.claims[key] = readClaim(f.object(key.c_str()), file, key);
  s.fig2 = readBarrel(f.object("fig2"), file);
  const Json& runs = f.object("runs");
  for (auto it = runs.begin(); it != runs.end(); ++it) {
    const Fields group(runs, file, "the runs");
    std::vector<RunRow>& rows = s.runs[it.key()];
    for (const Json& r : group.array(it.key().c_str())) {
      const Fields rf(r, file, "a run of '" + it.key() + "'");
      rows.push_back({rf.integer("run"), rf.integer("seed"), rf.numberOrNaN(metricName(Metric::MeanSpeed)),
                      rf.numberOrNaN(metricName(Metric::MeanAbsOmegaZ)), rf.string("meta")});
    }
  }
  const Json& videos = f.object("videos");
  for (auto it = videos.begin(); it != videos.end(); ++it) {
    const Fields vf(*it, file, "the video '" + it.key() + "'");
    s.videos[it.key()] = {vf.string("file"), vf.string("run_dir"), readPair(vf, "window_s"), vf.string("what")};
  }
  return s;
}

}  // namespace gso::store
