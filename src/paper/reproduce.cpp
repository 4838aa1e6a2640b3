#include "paper/reproduce.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "campaign/batch.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/workers.h"
#include "paper/analysis.h"
#include "paper/experiments.h"
#include "paper/figures.h"
#include "paper/report.h"
#include "run/run.h"
#include "run/scenes.h"
#include "run/video.h"
#include "store/json_file.h"
#include "store/paper_record.h"
#include "store/provenance.h"
#include "store/run_dirs.h"

namespace gso::paper {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

store::BarrelResult barrelResult(const BarrelAnalysis& a, const BarrelRule& rule) {
  store::BarrelResult b;
  b.window_s = {a.window_start_s, a.window_end_s};
  b.window_rule = a.window_rule;
  b.window_holds_sustained_reversal = a.window_holds_sustained_reversal;
  b.first_sustained_rolling_s = a.first_sustained_rolling_s;
  b.sustained_reversals_s = a.sustained_reversal_times;
  b.sustained_reversal_rate = a.sustained_reversal_rate;
  b.first_reversal_s = a.first_reversal_s;
  b.counting_s = rule.counting_s;
  b.velocity_reversals = a.reversals_counted;
  b.phi_range = a.phi_range;
  b.phi_full_turn = a.phi_full_turn;
  b.phi_residual_median = a.residual_median;
  return b;
}

// One row per complete run of a group: what the report's table of runs shows, with the run's meta.json as a
// path relative to the reproduction's directory (so the report's links work wherever the folder is copied).
std::vector<store::RunRow> runRows(const GroupRuns& g, const std::string& group_dir) {
  std::vector<store::RunRow> rows;
  for (size_t k = 0; k < g.index.size(); ++k) {
    rows.push_back({g.index[k], g.seed[k], g.mean_speed[k], g.mean_abs_omega_z[k],
                    group_dir + "/" + store::runDirName(g.index[k], g.runs) + "/" + store::RunRecord::kCompleteFile});
  }
  return rows;
}

}  // namespace

void drawFigure(const std::string& name, const std::string& in_dir, const std::string& out_base) {
  const fs::path in(in_dir);
  const auto claim = std::find_if(sphereClaims().begin(), sphereClaims().end(),
                                  [&](const SphereClaim& c) { return name == c.figure; });
  if (claim != sphereClaims().end()) {
    plotGroupsFigure((in / claim->guided.dir).string(), (in / kUnguided.dir).string(), claim->metric, out_base);
  } else if (name == kBarrel.figure) {
    const std::string run = (in / kBarrel.dir / store::runDirName(0, 1)).string();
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
  removeOldFile((out / store::PaperSummary::kFile).string());
  const auto t0 = std::chrono::steady_clock::now();

  // The Sphere's groups (each claim's guided group, then the unguided group they share), then the Barrel.
  std::vector<SphereGroup> groups;
  for (const SphereClaim& c : sphereClaims()) groups.push_back(c.guided);
  groups.push_back(kUnguided);
  long long failed = 0;
  for (const SphereGroup& g : groups) {
    campaign::BatchOptions b;
    b.scene_file = (scenes / g.scene).string();
    b.overrides = {fmt::format("duration={}", duration)};
    b.runs = runs;
    b.jobs = o.jobs;
    b.out_dir = (out / g.dir).string();
    b.progress = true;
    std::fprintf(stderr, "reproduce: %s: %lld runs of %.0f s\n", g.dir, runs, duration);
    failed += campaign::runBatch(b).failed;
  }
  {
    campaign::BatchOptions b;
    b.scene_file = (scenes / kBarrel.scene).string();
    b.overrides = {fmt::format("duration={}", barrel_duration)};
    b.runs = 1;
    b.jobs = 1;
    b.out_dir = (out / kBarrel.dir).string();
    b.progress = true;
    std::fprintf(stderr, "reproduce: %s: 1 run of %.0f s\n", kBarrel.dir, barrel_duration);
    failed += campaign::runBatch(b).failed;
  }

  std::map<std::string, GroupRuns> group_runs;  // by directory
  for (const SphereGroup& g : groups) group_runs[g.dir] = collectGroup((out / g.dir).string());
  const GroupRuns& unguided = group_runs.at(kUnguided.dir);
  const std::string barrel_run = (out / kBarrel.dir / store::runDirName(0, 1)).string();
  const BarrelRule barrel_rule;
  const BarrelAnalysis barrel = analyseBarrelRun(barrel_run, barrel_rule);
  store::PaperSummary s;
  s.program = store::Program::current();
  s.command = fmt::format("gso reproduce{} --out {}", o.quick ? " --quick" : "", o.out_dir) +
              (o.runs ? fmt::format(" --runs {}", *o.runs) : "") +
              (o.duration ? fmt::format(" --duration {}", *o.duration) : "") +
              (o.barrel_duration ? fmt::format(" --barrel-duration {}", *o.barrel_duration) : "");
  s.scale = {runs, duration, barrel_duration, o.quick};
  for (const SphereGroup& g : groups) s.scenes.emplace_back(g.scene);
  s.scenes.emplace_back(kBarrel.scene);
  for (const SphereGroup& g : groups) {
    const GroupRuns& r = group_runs.at(g.dir);
    s.failures.insert(s.failures.end(), r.failures.begin(), r.failures.end());
    s.runs[g.dir] = runRows(r, g.dir);
  }
  // The paper's claims, checked by the criteria of their one table, which summary.json carries to the report.
  for (const SphereClaim& c : sphereClaims()) {
    s.claims[c.figure] = checkClaim(c, group_runs.at(c.guided.dir), unguided);
  }
  s.fig2 = barrelResult(barrel, barrel_rule);
  s.runs[kBarrel.dir] = runRows(collectGroup((out / kBarrel.dir).string()), kBarrel.dir);

  for (const SphereClaim& c : sphereClaims()) {
    plotGroupsFigure((out / c.guided.dir).string(), (out / kUnguided.dir).string(), c.metric,
                     (fig_dir / c.figure).string());
  }
  plotBarrelFigure(barrel_run, barrel, (fig_dir / kBarrel.figure).string());

  const auto t_videos = std::chrono::steady_clock::now();
  if (o.video != nullptr) {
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
    // The first claim's guided run, the unguided run (by the first claim's metric), then the other claims'.
    const SphereClaim& first = sphereClaims().front();
    std::vector<Pick> picks{
        {first.video, first.guided.dir, first.guided.scene, &group_runs.at(first.guided.dir), first.metric},
        {kUnguidedVideo, kUnguided.dir, kUnguided.scene, &unguided, first.metric}};
    for (const SphereClaim& c : sphereClaims()) {
      if (&c != &first)
        picks.push_back({c.video, c.guided.dir, c.guided.scene, &group_runs.at(c.guided.dir), c.metric});
    }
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
      f.current = store::checkRun(f.run_dir, f.scene->table.toJson()).state == store::RunCheck::State::Complete;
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
      if (!f.current || !fs::exists(vo.out_file))
        run::renderRunVideo(f.run_dir.string(), vo, [&]() -> const render::VideoApi& { return *o.video; });
      s.videos[p.name] = {
          fs::relative(vo.out_file, out).string(),
          fs::relative(f.run_dir, out).string(),
          {clip_start, clip_end},
          fmt::format("{} run {} (median {} of its group), {:.0f}-{:.0f} s", p.group, f.run,
                      p.metric == Metric::MeanAbsOmegaZ ? "mean |ω_z|" : "mean speed", clip_start, clip_end)};
    }
  }
  const auto t_end = std::chrono::steady_clock::now();
  if (o.video != nullptr) {
    std::fprintf(stderr, "reproduce: videos: %zu filmed in %.1f s of %.1f s\n", s.videos.size(),
                 std::chrono::duration<double>(t_end - t_videos).count(),
                 std::chrono::duration<double>(t_end - t0).count());
  }
  writeFileAtomically((out / "report.md").string(), reportMarkdown(s));
  writeFileAtomically((out / "report.html").string(), reportHtml(s));
  writeFileAtomically((out / store::PaperSummary::kFile).string(), s.toJson().dump(2) + "\n");
  // The times differ from one identical reproduction to the next (and a resumed one reuses runs): they go to
  // timing.json, so that summary.json and the reports hold only results, as a batch's summary.json does.
  const json timing = {{"wall_time_s", std::chrono::duration<double>(t_end - t0).count()},
                       {"videos_wall_time_s", std::chrono::duration<double>(t_end - t_videos).count()}};
  writeFileAtomically((out / "timing.json").string(), timing.dump(2) + "\n");
  return failed;
}

}  // namespace gso::paper
