#include "paper/reproduce.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "campaign/batch.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/workers.h"
#include "paper/analysis.h"
#include "paper/figures.h"
#include "paper/paper_claims.h"
#include "paper/report.h"
#include "run/run.h"
#include "run/scenes.h"
#include "run/video.h"
#include "store/json_file.h"
#include "store/provenance.h"
#include "store/run_dirs.h"

namespace gso::paper {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// The batch directories of a reproduction, under its output directory.
// The paper's two Sphere claims (paper_claims.h): their guided groups' directories, scenes and metrics.
const SphereClaim& kSpeed = sphereClaims()[0];
const SphereClaim& kSpin = sphereClaims()[1];
constexpr const char* kUnguidedDir = "unguided";
constexpr const char* kBarrelDir = "fig2_barrel";

struct Group {
  std::string name;   // directory under out_dir
  std::string scene;  // file in scenes_dir
};

json comparisonJson(const GroupComparison& g) {
  const store::Comparison& c = g.stats;
  return {{"guided", {{"n", c.a.n}, {"mean", c.a.mean}, {"std", c.a.std}, {"runs", g.guided}}},
          {"unguided", {{"n", c.b.n}, {"mean", c.b.mean}, {"std", c.b.std}, {"runs", g.unguided}}},
          {"ratio", c.ratio},
          {"welch_t", c.t},
          {"welch_df", c.df},
          {"p_value", c.p},
          {"hedges_g", c.hedges_g},
          {"hedges_g_ci95", {c.g_low, c.g_high}},
          {"pass", g.pass}};
}

json barrelJson(const BarrelAnalysis& a) {
  json reversals = json::array();
  for (const double r : a.sustained_reversal_times) reversals.push_back(r);
  return {{"window_s", {a.window_start_s, a.window_end_s}},
          {"window_rule", a.window_rule},
          {"window_holds_sustained_reversal", a.window_holds_sustained_reversal},
          {"first_sustained_rolling_s", a.first_sustained_rolling_s},
          {"sustained_reversals_s", reversals},
          {"sustained_reversals_per_10min", a.sustained_reversals_per_10min},
          {"first_reversal_s", a.first_reversal_s},
          {"velocity_reversals_first_10min", a.reversals_counted},
          {"phi_range_first_10min_rad", a.phi_range},
          {"phi_full_turn_first_10min", a.phi_full_turn},
          {"nonrotational_residual_median_first_10min", a.residual_median}};
}

// One row per complete run of a group: what the report's table of runs shows, with the run's meta.json as a
// path relative to the reproduction's directory (so the report's links work wherever the folder is copied).
json runTableJson(const GroupRuns& g, const std::string& group_dir) {
  json rows = json::array();
  for (size_t k = 0; k < g.index.size(); ++k) {
    rows.push_back({{"run", g.index[k]},
                    {"seed", g.seed[k]},
                    {"mean_speed", g.mean_speed[k]},
                    {"mean_abs_omega_z", g.mean_abs_omega_z[k]},
                    {"meta", group_dir + "/" + store::runDirName(g.index[k], g.runs) + "/meta.json"}});
  }
  return rows;
}

}  // namespace

void drawFigure(const std::string& name, const std::string& in_dir, const std::string& out_base) {
  const fs::path in(in_dir);
  const auto claim = std::find_if(sphereClaims().begin(), sphereClaims().end(),
                                  [&](const SphereClaim& c) { return name == c.figure; });
  if (claim != sphereClaims().end()) {
    plotGroupsFigure((in / claim->guided_dir).string(), (in / kUnguidedDir).string(), claim->metric, out_base);
  } else if (name == "fig2") {
    const std::string run = (in / kBarrelDir / store::runDirName(0, 1)).string();
    plotBarrelFigure(run, analyseBarrelRun(run), out_base);
  } else {
    throw UserError("unknown figure '" + name + "' (fig2, fig3, fig4)");
  }
}

long long reproducePaper(const ReproduceOptions& o) {
  const long long runs = o.runs.value_or(o.quick ? 4 : 20);
  const double duration = o.duration.value_or(o.quick ? 600.0 : 3600.0);
  const double barrel_duration = o.barrel_duration.value_or(o.quick ? 600.0 : 1200.0);
  if (runs < 2 || runs > 10000) {
    throw UserError(fmt::format("--runs: reproduce needs 2 to 10000 runs per group, got {}", runs));
  }
  for (const auto& [flag, v] : {std::pair{"--duration", duration}, {"--barrel-duration", barrel_duration}}) {
    if (!(std::isfinite(v) && v > 0 && v <= 1e6)) {
      throw UserError(fmt::format("{}: a positive number of simulated seconds up to 1e6, got {}", flag, v));
    }
  }
  const fs::path out(o.out_dir), scenes(o.scenes_dir);
  ensureWritableDirectory(o.out_dir);
  const fs::path fig_dir = out / "figures";
  ensureWritableDirectory(fig_dir.string());
  removeOldFile((out / "summary.json").string());
  const auto t0 = std::chrono::steady_clock::now();

  const std::vector<Group> groups{
      {kSpeed.guided_dir, kSpeed.scene}, {kSpin.guided_dir, kSpin.scene}, {kUnguidedDir, "sphere_unguided.yaml"}};
  long long failed = 0;
  for (const auto& g : groups) {
    campaign::BatchOptions b;
    b.scene_file = (scenes / g.scene).string();
    b.overrides = {fmt::format("duration={}", duration)};
    b.runs = runs;
    b.jobs = o.jobs;
    b.out_dir = (out / g.name).string();
    b.progress = true;
    std::fprintf(stderr, "reproduce: %s: %lld runs of %.0f s\n", g.name.c_str(), runs, duration);
    failed += campaign::runBatch(b).failed;
  }
  {
    campaign::BatchOptions b;
    b.scene_file = (scenes / "fig2_barrel.yaml").string();
    b.overrides = {fmt::format("duration={}", barrel_duration)};
    b.runs = 1;
    b.jobs = 1;
    b.out_dir = (out / kBarrelDir).string();
    b.progress = true;
    std::fprintf(stderr, "reproduce: fig2_barrel: 1 run of %.0f s\n", barrel_duration);
    failed += campaign::runBatch(b).failed;
  }

  const GroupRuns speed = collectGroup((out / kSpeed.guided_dir).string()),
                  spin = collectGroup((out / kSpin.guided_dir).string()),
                  unguided = collectGroup((out / kUnguidedDir).string());
  const std::string barrel_run = (out / kBarrelDir / store::runDirName(0, 1)).string();
  const BarrelAnalysis barrel = analyseBarrelRun(barrel_run);
  json s;
  s["format"] = "gso-reproduce-1";
  s["program"] = store::programProvenance();
  s["command"] = fmt::format("gso reproduce{} --out {}", o.quick ? " --quick" : "", o.out_dir) +
                 (o.runs ? fmt::format(" --runs {}", *o.runs) : "") +
                 (o.duration ? fmt::format(" --duration {}", *o.duration) : "") +
                 (o.barrel_duration ? fmt::format(" --barrel-duration {}", *o.barrel_duration) : "");
  s["scale"] = {{"runs", runs}, {"duration_s", duration}, {"barrel_duration_s", barrel_duration}, {"quick", o.quick}};
  s["scenes"] = {kSpeed.scene, kSpin.scene, "sphere_unguided.yaml", "fig2_barrel.yaml"};
  s["failures"] = json::array();
  for (const GroupRuns* g : {&speed, &spin, &unguided}) {
    for (const RunFailure& f : g->failures) {
      s["failures"].push_back({{"run", f.run}, {"seed", f.seed}, {"error", f.error}});
    }
  }
  // The paper's claims, checked by the criteria of their one table, which summary.json carries to the report.
  for (const auto& [c, guided] : {std::pair<const SphereClaim&, const GroupRuns&>{kSpeed, speed}, {kSpin, spin}}) {
    json& f = s[c.figure];
    f = comparisonJson(compareGroups(guided, unguided, c.metric, c.min_ratio, c.max_p));
    f["metric"] = c.metric_text;
    f["claim"] = c.claim;
    f["paper_ratio"] = c.paper_ratio;
    f["criterion"] = {{"min_ratio", c.min_ratio}, {"max_p", c.max_p}};
  }
  s["fig2"] = barrelJson(barrel);
  s["runs"] = {{kSpeed.guided_dir, runTableJson(speed, kSpeed.guided_dir)},
               {kSpin.guided_dir, runTableJson(spin, kSpin.guided_dir)},
               {kUnguidedDir, runTableJson(unguided, kUnguidedDir)},
               {kBarrelDir, runTableJson(collectGroup((out / kBarrelDir).string()), kBarrelDir)}};

  for (const SphereClaim& c : sphereClaims()) {
    plotGroupsFigure((out / c.guided_dir).string(), (out / kUnguidedDir).string(), c.metric,
                     (fig_dir / c.figure).string());
  }
  plotBarrelFigure(barrel_run, barrel, (fig_dir / "fig2").string());

  s["videos"] = json::object();
  const auto t_videos = std::chrono::steady_clock::now();
  if (o.videos) {
    // A typical run is the one with the median run mean in its group. It is simulated again, its trace kept at
    // every control step from the strip charts' reach before the clip, and kClip seconds around the middle of
    // its duration are filmed at 540p and kFps: three clips take under a quarter of a full-scale reproduction's
    // wall time on two cores (docs/model.md §11).
    constexpr double kClip = 12.0;  // [s]
    constexpr double kFps = 25.0;   // [1/s]
    const fs::path vid_dir = out / "videos";
    ensureWritableDirectory(vid_dir.string());
    struct Pick {
      std::string name, group, scene_file;
      const GroupRuns* runs;
      Metric metric;
    };
    const std::vector<Pick> picks{{"speed_guided", kSpeed.guided_dir, kSpeed.scene, &speed, kSpeed.metric},
                                  {"unguided", kUnguidedDir, "sphere_unguided.yaml", &unguided, Metric::MeanSpeed},
                                  {"spin_guided", kSpin.guided_dir, kSpin.scene, &spin, kSpin.metric}};
    struct Film {
      long long run = -1;
      fs::path run_dir;
      std::unique_ptr<Scene> scene;
      bool current = false;  // kept from an earlier reproduce that ran with exactly these parameters
    };
    std::vector<Film> films(picks.size());
    const double t_mid = std::floor(duration / 2);
    const double clip_start = std::max(0.0, t_mid - kClip / 2), clip_end = t_mid + kClip / 2;
    for (size_t i = 0; i < picks.size(); ++i) {
      const Pick& p = picks[i];
      Film& f = films[i];
      f.run = typicalRun(*p.runs, p.metric);
      if (f.run < 0) continue;
      f.run_dir = vid_dir / (p.name + "-" + store::runDirName(f.run, runs));
      f.scene =
          run::openScene((scenes / p.scene_file).string(),
                         {fmt::format("seed={}", f.run), fmt::format("duration={}", clip_end), "output.trace_every=1"});
      const render::VideoParams& v = f.scene->params.video;
      f.scene->table.applyOverride(
          fmt::format("output.trace_from={}", std::max(0.0, clip_start - std::max(v.window, v.trail_seconds))));
      f.current = fs::exists(f.run_dir / "meta.json") &&
                  store::readJsonFile(f.run_dir / "meta.json").value("params", json()) == f.scene->table.toJson();
    }
    // The runs are simulated side by side (each is independent and seeded), then filmed one after another:
    // filming keeps both cores busy by itself.
    std::vector<Film*> to_run;
    for (Film& f : films) {
      if (f.run >= 0 && !f.current) to_run.push_back(&f);
    }
    runOnWorkers(static_cast<long long>(to_run.size()), o.jobs, [&](long long k) {
      Film& f = *to_run[static_cast<size_t>(k)];
      run::RunOptions ro;
      ro.out_dir = f.run_dir.string();
      run::runScene(*f.scene, ro);
    });
    for (size_t i = 0; i < picks.size(); ++i) {
      const Pick& p = picks[i];
      const Film& f = films[i];
      if (f.run < 0) continue;
      run::VideoOptions vo;
      vo.out_file = (vid_dir / (p.name + ".mp4")).string();
      vo.overrides = {fmt::format("video.start={}", clip_start), fmt::format("video.end={}", clip_end),
                      fmt::format("video.fps={}", kFps), "video.width=960", "video.height=540"};
      vo.progress = true;
      if (!f.current || !fs::exists(vo.out_file)) run::renderRunVideo(f.run_dir.string(), vo);
      s["videos"][p.name] = {
          {"file", fs::relative(vo.out_file, out).string()},
          {"run_dir", fs::relative(f.run_dir, out).string()},
          {"window_s", {clip_start, clip_end}},
          {"what", fmt::format("{} run {} (median {} of its group), {:.0f}-{:.0f} s", p.group, f.run,
                               p.metric == Metric::MeanAbsOmegaZ ? "mean |ω_z|" : "mean speed", clip_start, clip_end)}};
    }
  }
  const auto t_end = std::chrono::steady_clock::now();
  if (o.videos) {
    std::fprintf(stderr, "reproduce: videos: %zu filmed in %.1f s of %.1f s\n", s["videos"].size(),
                 std::chrono::duration<double>(t_end - t_videos).count(),
                 std::chrono::duration<double>(t_end - t0).count());
  }
  writeFileAtomically((out / "report.md").string(), reportMarkdown(s));
  writeFileAtomically((out / "report.html").string(), reportHtml(s));
  writeFileAtomically((out / "summary.json").string(), s.dump(2) + "\n");
  // The times differ from one identical reproduction to the next (and a resumed one reuses runs): they go to
  // timing.json, so that summary.json and the reports hold only results, as a batch's summary.json does.
  const json timing = {{"wall_time_s", std::chrono::duration<double>(t_end - t0).count()},
                       {"videos_wall_time_s", std::chrono::duration<double>(t_end - t_videos).count()}};
  writeFileAtomically((out / "timing.json").string(), timing.dump(2) + "\n");
  return failed;
}

}  // namespace gso::paper
