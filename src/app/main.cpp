// The gso command line. User errors (bad scene, flag or path) and a machine that cannot run it (disk full,
// out of memory) print one message and exit 2; a run
// that diverged, or a batch or sweep that is not complete (`gso merge`), exits 3; a failure of the renderer
// or the video encoder, or a video module that cannot be loaded, exits 4; internal invariant failures abort. The
// renderer and encoder are a module loaded only to film (render/video_module.h): every other command starts without
// GL, OpenCV or FFmpeg.
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <unistd.h>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <new>
#include <optional>

#include "campaign/batch.h"
#include "campaign/slurm.h"
#include "campaign/sweep.h"
#include "core/error.h"
#include "core/interrupt.h"
#include "core/process.h"
#include "core/quote.h"
#include "core/version.h"
#include "paper/figures.h"
#include "paper/reproduce.h"
#include "paper/studies.h"
#include "render/frame_renderer.h"
#include "render/video_module.h"
#include "render/video_writer.h"
#include "run/golden_scenes.h"
#include "run/replay.h"
#include "run/run.h"
#include "run/scenes.h"
#include "run/video.h"
#include "scene/scene_params.h"
#include "store/metrics.h"
#include "store/records.h"

namespace {

namespace fs = std::filesystem;

constexpr int kExitUserError = 2;
constexpr int kExitDiverged = 3;
constexpr int kExitIncomplete = 3;
constexpr int kExitRenderFailed = 4;

// A path or name in a report line, its control and invisible characters escaped: a newline in --out stays on the line.
std::string shown(const std::string& text) { return gso::escapeInvisible(text); }

// Where gso finds its data: relative to its own executable, so an installed tree can be moved. No source path
// is compiled in; a gso in its build directory finds the source tree through a file CMake writes beside it.
struct Locations {
  fs::path exe;  // this gso's own path; empty when /proc/self/exe cannot be read
  fs::path exe_dir;
  fs::path source_tree;                          // empty unless this gso runs from its build directory
  gso::run::ShippedScenes scenes{{}};            // the installed layout's, else the source tree's
  std::vector<std::string> video_module_places;  // where gso-video.so may be, in order

  static Locations find() {
    Locations l;
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (ec) return l;
    l.exe = exe;
    l.exe_dir = exe.parent_path();
    std::ifstream recorded(l.exe_dir / "gso-source-tree");
    std::string line;
    if (std::getline(recorded, line) && !line.empty() && fs::is_directory(line, ec)) l.source_tree = line;
    std::vector<std::string> scene_places{(l.exe_dir / GSO_INSTALLED_SCENES_FROM_BIN).lexically_normal().string()};
    if (!l.source_tree.empty()) scene_places.push_back((l.source_tree / "scenes").string());
    l.scenes = gso::run::ShippedScenes(scene_places);
    // The video module: beside gso (where the build puts it), and for a gso outside its build directory also
    // where the install put it.
    l.video_module_places.push_back((l.exe_dir / gso::render::kVideoModuleFile).string());
    if (l.source_tree.empty()) {
      l.video_module_places.push_back((l.exe_dir / GSO_VIDEO_MODULE_FROM_BIN).lexically_normal().string());
    }
    return l;
  }
};

const Locations& locations() {
  static const Locations l = Locations::find();
  return l;
}

// The renderer, overlay and encoder, loaded when the first thing is to be filmed: before a run that is to be
// filmed is simulated, so that a missing module is reported before the run, not after it. `without` says how to
// do the rest without it.
const gso::render::VideoApi& videoModule(const char* without = nullptr) {
  try {
    return gso::render::loadVideoModule(locations().video_module_places);
  } catch (const gso::render::VideoModuleError& e) {
    if (without == nullptr) throw;
    throw gso::render::VideoModuleError(std::string(e.what()) + "; " + without);
  }
}

std::string versionText() {
  std::string text = fmt::format("gso {} ({})\nphysics: {}\n", gso::kVersion, gso::kGitDescribe, gso::kSimbodyBuild);
  const std::string module = gso::render::findVideoModule(locations().video_module_places);
  if (module.empty()) {
    text += fmt::format("filming: not available: no video module {} (looked for {})", gso::render::kVideoModuleFile,
                        fmt::join(locations().video_module_places, ", "));
  } else {
    text += "filming: video module " + module + " (found; loaded and checked only to film)";
  }
  return text;
}

// A scene argument: a file, or a shipped scene's bare name ("fig3_speed", "fig3_speed.yaml").
std::string resolveScene(const std::string& arg) { return locations().scenes.resolve(arg); }

struct SceneFlags {
  std::string scene;
  std::vector<std::string> sets;
  std::optional<std::string> seed, duration;  // given (even empty, which is refused) or not
};

void addSceneFlags(CLI::App* cmd, SceneFlags& f) {
  cmd->add_option("scene", f.scene, "scene file (YAML), or the name of a shipped scene such as fig3_speed")->required();
  cmd->add_option("--set", f.sets, "override a parameter: key.path=value (repeatable)");
  cmd->add_option("--seed", f.seed, "seed of the run (overrides the scene's seed)");
  cmd->add_option("--duration", f.duration, "simulated time, e.g. 90s, 60m, 1h (overrides the scene's)");
}

std::unique_ptr<gso::Scene> load(const SceneFlags& f) {
  return gso::run::openSceneWithFlags(resolveScene(f.scene), f.sets, f.seed, f.duration);
}

void reportVideo(const gso::run::VideoResult& v) {
  std::fprintf(stderr, "gso: %lld frames (%.1f s of %s video) in %.1f s (%.1f fps) with %s -> %s\n", v.frames,
               v.video_seconds, v.codec.c_str(), v.wall_time, v.frames / std::max(v.wall_time, 1e-9),
               v.renderer.c_str(), shown(v.file).c_str());
}

int cmdRun(const SceneFlags& f, const std::string& out, bool video, bool resume) {
  const auto scene_ptr = load(f);
  const gso::Scene& scene = *scene_ptr;
  // Every video.* setting is checked before the run, which would otherwise be simulated and left without its video.
  const gso::render::VideoApi* video_api = nullptr;
  if (video) {
    gso::run::checkFilming(scene.params);
    video_api = &videoModule("without --video, gso runs the scene unfilmed");
    // A renderer that cannot start (no GL context, a shader that does not build) is also reported before the run.
    const gso::render::VideoParams& v = scene.params.video;
    video_api->make_renderer(v.render, v.renderer == gso::render::RendererKind::Null);
  }
  gso::run::RunOptions opt;
  opt.out_dir = out.empty() ? "outputs/" + scene.params.name : out;
  opt.progress = true;
  opt.background_trace = true;
  opt.resume = resume;
  const auto r = gso::run::runScene(scene, opt);
  if (resume) std::fprintf(stderr, "gso: %s: continued from its checkpoint\n", shown(opt.out_dir).c_str());
  if (!r.removed.empty()) {
    std::fprintf(stderr, "gso: %s held an earlier run: removed its %s first\n", shown(opt.out_dir).c_str(),
                 fmt::format("{}", fmt::join(r.removed, ", ")).c_str());
  }
  if (!r.ok) {
    std::fprintf(stderr, "gso: %s (details in %s/error.json)\n", r.error.c_str(), shown(opt.out_dir).c_str());
    return kExitDiverged;
  }
  std::fprintf(stderr, "gso: %s: %.0f s simulated in %.2f s (%.0fx real time), mean speed %.3f m/s -> %s\n",
               shown(scene.params.name).c_str(), r.summary.simulated_time, r.wall_time, r.summary.real_time_factor,
               r.summary.mean_speed, shown(opt.out_dir).c_str());
  if (video) {
    // Filmed from the recorded trace, exactly as `gso render` would film it afterwards.
    gso::run::VideoOptions vo;
    vo.progress = true;
    reportVideo(
        gso::run::renderRunVideo(opt.out_dir, vo, [&]() -> const gso::render::VideoApi& { return *video_api; }));
  }
  return 0;
}

int cmdRender(const std::string& dir, const std::string& camera, const std::string& out,
              const std::vector<std::string>& sets) {
  gso::run::VideoOptions vo;
  vo.out_file = out;
  vo.overrides = sets;
  if (!camera.empty()) vo.overrides.push_back("video.camera=" + camera);
  vo.progress = true;
  reportVideo(gso::run::renderRunVideo(dir, vo, []() -> const gso::render::VideoApi& { return videoModule(); }));
  return 0;
}

int cmdGolden(bool update, std::string dir) {
  if (!update) {
    std::fprintf(stderr, "gso golden: the golden images are compared by ctest; regenerate them with --update\n");
    return kExitUserError;
  }
  if (dir.empty()) {
    const fs::path source = locations().source_tree;
    if (source.empty()) {
      throw gso::UserError(
          "gso golden --update: this gso does not run from a build directory, so it knows no source tree "
          "to write tests/golden into; pass --dir DIR");
    }
    dir = (source / "tests" / "golden").string();
  }
  const int n = gso::run::updateGoldenImages(dir, []() -> const gso::render::VideoApi& { return videoModule(); });
  std::fprintf(stderr, "gso: wrote %d golden images and MESA_VERSION.txt to %s\n", n, shown(dir).c_str());
  return 0;
}

int cmdReplay(const std::string& sensors, const SceneFlags& f, const std::string& out) {
  const auto scene_ptr = load(f);
  const gso::Scene& scene = *scene_ptr;
  const std::string dir = out.empty() ? "outputs/replay-" + scene.params.name : out;
  const auto r = gso::run::replaySensors(scene, sensors, dir);
  std::fprintf(stderr, "gso: replayed %lld steps of %d sensors (columns %s*) -> %s\n", r.steps, r.sensors,
               r.input_columns.c_str(), shown(dir).c_str());
  return 0;
}

// The one parse of a number flag: the whole text an integer in [lo, hi], or a finite real in (lo, hi], refused
// with the text the user typed otherwise (CLI11's own conversion clamped 99999999999999999999 to the largest long
// long, which then passed as a seed, and reported "-5" as the seed it made of it).
long long integerFlag(const std::string& flag, const std::string& text, long long lo, long long hi) {
  long long v = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (text.empty() || ec != std::errc() || ptr != end || v < lo || v > hi) {
    throw gso::UserError(fmt::format("{} {} is not an integer from {} to {}", flag, gso::quoteValue(text), lo, hi));
  }
  return v;
}

double realFlag(const std::string& flag, const std::string& text, double lo, double hi) {
  double v = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (text.empty() || ec != std::errc() || ptr != end || !std::isfinite(v) || !(v > lo && v <= hi)) {
    throw gso::UserError(
        fmt::format("{} {} is not a number above {} and at most {}", flag, gso::quoteValue(text), lo, hi));
  }
  return v;
}

template <class T>
CLI::Option* addInteger(CLI::App* cmd, const std::string& flag, T& target, long long lo, long long hi,
                        const std::string& description) {
  return cmd->add_option_function<std::string>(
      flag,
      [&target, flag, lo, hi](const std::string& text) { target = static_cast<T>(integerFlag(flag, text, lo, hi)); },
      description);
}

CLI::Option* addReal(CLI::App* cmd, const std::string& flag, std::optional<double>& target, double lo, double hi,
                     const std::string& description) {
  return cmd->add_option_function<std::string>(
      flag, [&target, flag, lo, hi](const std::string& text) { target = realFlag(flag, text, lo, hi); }, description);
}

constexpr long long kMaxSeed = std::numeric_limits<long long>::max();
constexpr long long kMaxJobs = 1000000;

struct SlurmFlags {
  bool enabled = false;
  gso::campaign::SlurmOptions options;
  std::string shard;  // --shard I/K
};

void addShardAndSlurmFlags(CLI::App* cmd, SlurmFlags& f) {
  cmd->add_option("--shard", f.shard, "run only shard I of K (I/K): a fixed share of the runs; gso merge DIR after");
  cmd->add_flag("--slurm", f.enabled, "submit to Slurm as an array job of shards and a merge job (sbatch)");
  cmd->add_option("--partition", f.options.partition, "Slurm partition (with --slurm)");
  cmd->add_option("--time", f.options.time, "Slurm time limit per task, e.g. 2:00:00 (with --slurm)");
  addInteger(cmd, "--cpus-per-task", f.options.cpus_per_task, 1, 4096,
             "CPUs, and gso jobs, per task (with --slurm; 1)");
  addInteger(cmd, "--max-parallel", f.options.max_parallel, 0, kMaxJobs, "at most K tasks at once (with --slurm)");
  addInteger(cmd, "--shards", f.options.shards, 0, kMaxJobs,
             "array tasks (with --slurm; default: runs / cpus-per-task)");
  cmd->add_option("--sbatch-arg", f.options.sbatch_args, "one more sbatch option, e.g. --account=abc (repeatable)");
  cmd->add_flag("--dry-run", f.options.dry_run, "with --slurm: write DIR/slurm/*.sh and print the commands only");
}

fs::path absolute(const std::string& p) { return fs::absolute(p).lexically_normal(); }

int submitted(const gso::campaign::SlurmSubmission& sub, const std::string& dir, bool dry_run) {
  std::fprintf(stderr, "gso: wrote %s (%lld array tasks) and %s\n", shown(sub.job_script).c_str(), sub.shards,
               shown(sub.merge_script).c_str());
  for (const auto& argv : sub.commands) {
    std::string line;
    for (const auto& a : argv) line += (line.empty() ? "" : " ") + gso::shellQuote(a);
    std::printf("%s\n", line.c_str());
  }
  if (dry_run) {
    std::fprintf(stderr, "gso: dry run: nothing submitted\n");
  } else {
    std::fprintf(stderr, "gso: submitted array job %s and merge job %s (afterany); logs in %s/slurm/\n",
                 sub.array_job_id.c_str(), sub.merge_job_id.c_str(), shown(dir).c_str());
  }
  return 0;
}

// Writes and submits the Slurm scripts for `task` (gso's arguments without --out, --shard and --jobs), the
// tasks and the merge calling this gso by its absolute path.
int submitJob(const SlurmFlags& slurm, const std::string& out_dir, long long items, std::vector<std::string> task) {
  gso::campaign::validateSlurm(slurm.options, items);
  const fs::path exe = locations().exe;
  if (exe.empty()) throw gso::UserError("--slurm: cannot find this gso's own path (/proc/self/exe)");
  gso::campaign::SlurmJob job;
  job.name = fs::path(out_dir).filename().string();
  job.out_dir = out_dir;
  job.items = items;
  job.task_command = {exe.string()};
  job.task_command.insert(job.task_command.end(), task.begin(), task.end());
  job.task_command.insert(job.task_command.end(), {"--out", out_dir});
  job.merge_command = {exe.string(), "merge", out_dir};
  return submitted(gso::campaign::submitToSlurm(slurm.options, job), out_dir, slurm.options.dry_run);
}

// The last words of a batch or sweep run here: what was written, or what is left to gso merge, and the exit
// status.
int finished(bool summarised, long long busy, long long failed, const std::string& out_dir, const char* written,
             const char* left_to_merge) {
  if (summarised) {
    std::fprintf(stderr, " -> %s/%s\n", shown(out_dir).c_str(), written);
  } else if (busy > 0) {
    std::fprintf(stderr, "; %lld runs were being run by another gso process: gso merge %s once it is done\n", busy,
                 shown(out_dir).c_str());
    return kExitIncomplete;
  } else {
    std::fprintf(stderr, "; the %s: gso merge %s once every shard is done\n", left_to_merge, shown(out_dir).c_str());
  }
  return failed > 0 ? kExitDiverged : 0;
}

std::string shardText(const gso::campaign::Shard& s) {
  return s.whole() ? "" : fmt::format(" shard {}/{}", s.index, s.count);
}

// Slurm flags without --slurm are a mistake worth saying.
void checkSlurmFlagsNeedSlurm(CLI::App* cmd, const SlurmFlags& f) {
  if (f.enabled) {
    if (!f.shard.empty()) throw gso::UserError("--shard and --slurm: --slurm makes the shards itself");
    return;
  }
  for (const char* flag :
       {"--partition", "--time", "--cpus-per-task", "--max-parallel", "--shards", "--sbatch-arg", "--dry-run"}) {
    if (cmd->count(flag) > 0) throw gso::UserError(std::string(flag) + " needs --slurm");
  }
}

int cmdBatch(CLI::App* cmd, gso::campaign::BatchOptions opt, const SlurmFlags& slurm) {
  checkSlurmFlagsNeedSlurm(cmd, slurm);
  opt.progress = true;
  opt.scene_file = resolveScene(opt.scene_file);
  if (!slurm.shard.empty()) opt.shard = gso::campaign::parseShard(slurm.shard);
  if (slurm.enabled) {
    opt.scene_file = absolute(opt.scene_file).string();
    opt.out_dir = absolute(opt.out_dir).string();
    gso::campaign::validateBatch(opt);
    std::vector<std::string> task{"batch",   opt.scene_file,           "--runs", std::to_string(opt.runs),
                                  "--seed0", std::to_string(opt.seed0)};
    for (const auto& o : opt.overrides) task.insert(task.end(), {"--set", o});
    return submitJob(slurm, opt.out_dir, opt.runs, task);
  }
  const auto r = gso::campaign::runBatch(opt);
  std::fprintf(stderr, "gso: batch %s%s: %lld complete (%lld kept from before), %lld failed",
               shown(opt.scene_file).c_str(), shardText(opt.shard).c_str(), r.complete, r.skipped_existing, r.failed);
  return finished(r.summarised, r.busy, r.failed, opt.out_dir, "summary.csv", "summaries");
}

int cmdSweep(CLI::App* cmd, gso::campaign::SweepOptions opt, const std::vector<std::string>& grid,
             const SlurmFlags& slurm) {
  checkSlurmFlagsNeedSlurm(cmd, slurm);
  opt.progress = true;
  opt.scene_file = resolveScene(opt.scene_file);
  for (const auto& g : grid) opt.grid.push_back(gso::campaign::parseGridAxis(g));
  if (!slurm.shard.empty()) opt.shard = gso::campaign::parseShard(slurm.shard);
  if (slurm.enabled) {
    opt.scene_file = absolute(opt.scene_file).string();
    opt.out_dir = absolute(opt.out_dir).string();
    gso::campaign::validateSweep(opt);
    std::vector<std::string> task{"sweep", opt.scene_file};
    for (const auto& g : grid) task.insert(task.end(), {"--grid", g});
    task.insert(task.end(), {"--runs", std::to_string(opt.runs), "--seed0", std::to_string(opt.seed0)});
    for (const auto& o : opt.overrides) task.insert(task.end(), {"--set", o});
    return submitJob(slurm, opt.out_dir, opt.runs * static_cast<long long>(gso::campaign::sweepCells(opt.grid).size()),
                     task);
  }
  const auto r = gso::campaign::runSweep(opt);
  std::fprintf(stderr, "gso: sweep%s of %lld cells: %lld runs complete (%lld kept from before), %lld failed",
               shardText(opt.shard).c_str(), r.cells, r.complete, r.kept, r.failed);
  return finished(r.summarised, r.busy, r.failed, opt.out_dir, "runs.csv, cells.csv", "tables");
}

int cmdFigure(const std::string& name, std::string in, std::string out, const std::string& x, const std::string& metric,
              const std::string& by, const std::vector<std::string>& where) {
  const bool sweep = name == "sweep";
  if (!sweep) {
    for (const auto& [flag, value] : {std::pair{"--x", &x}, {"--metric", &metric}, {"--by", &by}}) {
      if (!value->empty()) throw gso::UserError(std::string(flag) + " is for gso figure sweep");
    }
    if (!where.empty()) throw gso::UserError("--where is for gso figure sweep");
    if (out.empty()) throw gso::UserError("gso figure " + name + ": --out BASE is required");
    if (in.empty()) in = "outputs/paper";
  } else {
    if (in.empty()) throw gso::UserError("gso figure sweep: --in SWEEP_DIR is required");
    if (x.empty() || metric.empty()) throw gso::UserError("gso figure sweep: --x KEY and --metric METRIC are required");
    if (out.empty()) {
      out = (fs::path(in) / "figures" / (metric + "-vs-" + x + (by.empty() ? "" : "-by-" + by))).string();
    }
  }
  const std::string out_given = out;
  for (const char* ext : {".png", ".svg", ".pdf"}) {
    if (out.size() >= 4 && out.compare(out.size() - 4, 4, ext) == 0) out.resize(out.size() - 4);
  }
  // The base names files: a directory (DIR/, DIR/., an existing DIR) would give hidden DIR/.png, .svg, .pdf.
  const std::string base = fs::path(out).filename().string();
  std::error_code ec;
  if (base.empty() || base == "." || base == ".." || fs::is_directory(out, ec)) {
    throw gso::UserError("gso figure: --out '" + out_given +
                         "' names a directory: --out takes a file name, e.g. DIR/fig3 for DIR/fig3.png, .svg, .pdf");
  }
  if (sweep) {
    gso::paper::plotSweepFigure(in, x, metric, by, out, where);
  } else {
    gso::paper::drawFigure(name, in, out);
  }
  std::fprintf(stderr, "gso: wrote %s.png, %s.svg and %s.pdf\n", shown(out).c_str(), shown(out).c_str(),
               shown(out).c_str());
  return 0;
}

int cmdMerge(const std::string& dir) {
  std::error_code ec;
  if (fs::exists(fs::path(dir) / gso::store::SweepRecord::kFile, ec)) {
    const auto r = gso::campaign::mergeSweep(dir);
    std::fprintf(stderr,
                 "gso: merged a sweep of %lld cells: %lld runs complete, %lld failed -> %s/runs.csv, cells.csv\n",
                 r.cells, r.complete, r.failed, shown(dir).c_str());
    return r.failed > 0 ? kExitDiverged : 0;
  }
  if (!fs::exists(fs::path(dir) / gso::store::BatchRecord::kFile, ec)) {
    throw gso::UserError("'" + dir + "' holds neither a batch (batch.json) nor a sweep (sweep.json)");
  }
  const auto r = gso::campaign::mergeBatch(gso::campaign::readBatchRecord(dir));
  std::fprintf(stderr, "gso: merged a batch: %lld complete, %lld failed -> %s/summary.csv\n", r.complete, r.failed,
               shown(dir).c_str());
  return r.failed > 0 ? kExitDiverged : 0;
}

// gso analyse: a study's measures (paper/studies.h).
int cmdAnalyse(const std::string& what, const std::string& dir) {
  const gso::paper::StudyTables t = gso::paper::analyseStudy(what, dir);
  std::fprintf(stderr, "gso: analysed %lld runs of the %s study -> %s/%s\n", t.runs, what.c_str(), shown(dir).c_str(),
               fmt::format("{}", fmt::join(t.tables, ", ")).c_str());
  return 0;
}

int cmdReproduce(gso::paper::ReproduceOptions o, bool videos) {
  if (o.scenes_dir.empty()) {
    if (locations().scenes.dir().empty()) {
      throw gso::UserError("gso reproduce: no scenes directory found (looked in " + locations().scenes.triedList() +
                           "); pass --scenes DIR");
    }
    o.scenes_dir = locations().scenes.dir();
  }
  if (videos) o.video = &videoModule("gso reproduce --no-video reproduces the paper without its videos");
  const long long failed = gso::paper::reproducePaper(o);
  std::fprintf(stderr, "gso: reproduce: report in %s/report.md and report.html, numbers in %s/summary.json%s\n",
               shown(o.out_dir).c_str(), shown(o.out_dir).c_str(), failed ? " (some runs failed: see the report)" : "");
  return failed > 0 ? kExitDiverged : 0;
}

int cmdColumns(const SceneFlags& f, bool markdown) {
  const auto scene = load(f);
  const auto schema = gso::run::traceSchema(*scene);
  if (markdown) {
    std::cout << schema.markdown();
    return 0;
  }
  for (const auto& g : schema.groups()) {
    if (g.size() > 0)
      std::cout << g.pattern() << "\t" << (g.unit.empty() ? "-" : g.unit) << "\t" << g.description << "\n";
  }
  return 0;
}

int cmdParams(const SceneFlags& f, bool json) {
  const auto scene_ptr = load(f);
  const gso::Scene& scene = *scene_ptr;
  if (json) {
    std::cout << scene.table.describeJson().dump(2) << "\n";
  } else {
    std::cout << scene.table.describe();
  }
  return 0;
}

// Running out of memory where no handler can catch it (a destructor, a library's own thread) would abort:
// it is reported as any other out-of-memory, with exit status 2. Temporary files may stay behind; the next
// run or resume removes them.
[[noreturn]] void onTerminate() {
  if (const std::exception_ptr e = std::current_exception()) {
    try {
      std::rethrow_exception(e);
    } catch (const std::bad_alloc&) {
      static const char msg[] =
          "gso: error: out of memory (a memory limit such as ulimit -v); complete runs are kept\n";
      [[maybe_unused]] const ssize_t n = ::write(2, msg, sizeof msg - 1);
      ::_exit(kExitUserError);
    } catch (...) {
    }
  }
  std::abort();
}

}  // namespace

int main(int argc, char** argv) {
  std::set_terminate(onTerminate);
  CLI::App app{"gso: guided self-organisation experiments, recorded"};
  app.set_version_flag("--version", std::function<std::string()>(versionText),
                       "print the version, the physics engine's build and whether filming is available");
  app.require_subcommand(1);

  SceneFlags run_flags, params_flags;
  std::string run_out;
  bool run_video = false, run_resume = false;
  bool params_json = false;
  CLI::App* run = app.add_subcommand("run", "simulate a scene and write trace.csv and meta.json");
  addSceneFlags(run, run_flags);
  run->add_option("--out", run_out, "run directory (default: outputs/<scene name>)");
  run->add_flag("--video", run_video, "also write RUN_DIR/video.mp4 (settings: video.* keys)");
  run->add_flag("--resume", run_resume,
                "continue a killed run from its checkpoint (output.checkpoint_every) in the run directory");
  CLI::App* params = app.add_subcommand("params", "list every parameter with the value in force");
  addSceneFlags(params, params_flags);
  params->add_flag("--json", params_json, "as JSON");

  bool metrics_markdown = false;
  CLI::App* metrics = app.add_subcommand("metrics", "list what gso measures per run: name, unit, file, meaning");
  metrics->add_flag("--markdown", metrics_markdown, "as a Markdown table (the README's table)");
  SceneFlags columns_flags;
  bool columns_markdown = false;
  CLI::App* columns = app.add_subcommand("columns", "list the columns of the scene's trace.csv, with units");
  addSceneFlags(columns, columns_flags);
  columns->add_flag("--markdown", columns_markdown, "as a Markdown table (the README's table)");

  SceneFlags replay_flags;
  std::string replay_sensors, replay_out;
  CLI::App* replay = app.add_subcommand("replay", "run a scene's controller open loop on a recorded sensor stream");
  replay->add_option("sensors", replay_sensors, "CSV with columns x0..x(n-1) (or xn0..), optional t and r")->required();
  replay->add_option("--scene", replay_flags.scene, "scene file giving the controller and seed")->required();
  replay->add_option("--set", replay_flags.sets, "override a parameter: key.path=value (repeatable)");
  replay->add_option("--seed", replay_flags.seed, "seed (overrides the scene's)");
  replay->add_option("--out", replay_out, "output directory (default: outputs/replay-<scene name>)");

  gso::campaign::BatchOptions batch_opt;
  CLI::App* batch = app.add_subcommand("batch", "run a scene for N seeds on a thread pool; resumable");
  batch->add_option("scene", batch_opt.scene_file, "scene file (YAML), or the name of a shipped scene")->required();
  addInteger(batch, "--runs", batch_opt.runs, 1, gso::store::kMaxRuns, "number of runs (seeds seed0 .. seed0+N-1)")
      ->required();
  addInteger(batch, "--seed0", batch_opt.seed0, 0, kMaxSeed, "first seed (default 0)");
  addInteger(batch, "--jobs", batch_opt.jobs, 0, kMaxJobs, "worker threads (default: number of cores)");
  batch->add_option("--out", batch_opt.out_dir, "batch directory: run-NNN/, summary.csv, summary.json")->required();
  batch->add_option("--set", batch_opt.overrides, "override a parameter: key.path=value (repeatable)");

  SlurmFlags batch_slurm;
  addShardAndSlurmFlags(batch, batch_slurm);

  gso::campaign::SweepOptions sweep_opt;
  std::vector<std::string> sweep_grid;
  SlurmFlags sweep_slurm;
  CLI::App* sweep = app.add_subcommand("sweep", "run a scene over a grid of parameter values x N seeds; resumable");
  sweep->add_option("scene", sweep_opt.scene_file, "scene file (YAML), or the name of a shipped scene")->required();
  sweep->add_option("--grid", sweep_grid, "key=v1,v2,...: one axis of the grid (repeatable; cells: the product)")
      ->required();
  addInteger(sweep, "--runs", sweep_opt.runs, 1, gso::store::kMaxRuns, "seeds per cell (seed0 .. seed0+N-1)")
      ->required();
  addInteger(sweep, "--seed0", sweep_opt.seed0, 0, kMaxSeed, "first seed (default 0)");
  addInteger(sweep, "--jobs", sweep_opt.jobs, 0, kMaxJobs, "worker threads (default: number of cores)");
  sweep->add_option("--out", sweep_opt.out_dir, "sweep directory: sweep.json, one batch per cell, runs.csv, cells.csv")
      ->required();
  sweep->add_option("--set", sweep_opt.overrides, "override a parameter in every cell: key.path=value (repeatable)");
  addShardAndSlurmFlags(sweep, sweep_slurm);

  std::string analyse_what, analyse_dir;
  CLI::App* analyse = app.add_subcommand(
      "analyse", "measure every run of a study (barrel: rolling, reversals, C, phi; sphere: ratios, p, g)");
  analyse->add_option("what", analyse_what, "barrel (a Barrel sweep) or sphere (bench/sphere-study's directory)")
      ->required();
  analyse->add_option("dir", analyse_dir, "the sweep or study directory")->required();

  std::string merge_dir;
  CLI::App* merge = app.add_subcommand("merge", "write a sharded batch's or sweep's summaries once every run is done");
  merge->add_option("dir", merge_dir, "the batch or sweep directory")->required();

  std::string render_dir, render_camera, render_out;
  std::vector<std::string> render_sets;
  CLI::App* render = app.add_subcommand("render", "film a recorded run again without simulating it");
  render->add_option("run_dir", render_dir, "a directory written by gso run")->required();
  render->add_option("--camera", render_camera, "chase, fixed or top (video.camera)");
  render->add_option("--out", render_out, "MP4 file (default: RUN_DIR/video.mp4)");
  render->add_option("--set", render_sets, "override a video parameter: video.key=value (repeatable)");

  gso::paper::ReproduceOptions repro;
  bool repro_no_video = false;
  CLI::App* reproduce = app.add_subcommand("reproduce", "rerun the paper's experiments; write figures and a report");
  reproduce->add_flag("--quick", repro.quick, "4 + 4 runs of 10 minutes instead of 20 + 20 of 60");
  addInteger(reproduce, "--jobs", repro.jobs, 0, kMaxJobs, "worker threads (default: number of cores)");
  reproduce->add_option("--out", repro.out_dir, "output directory (default: outputs/paper)");
  addInteger(reproduce, "--runs", repro.runs, 2, 10000, "runs per group (overrides the scale)");
  addReal(reproduce, "--duration", repro.duration, 0.0, 1e6, "simulated seconds per Sphere run (overrides the scale)");
  addReal(reproduce, "--barrel-duration", repro.barrel_duration, 0.0, 1e6, "simulated seconds of the Barrel run");
  reproduce->add_option("--scenes", repro.scenes_dir,
                        "directory of the scene files (default: the installed share/gso/scenes, or the source "
                        "tree's scenes/ when run from the build directory)");
  reproduce->add_flag("--no-video", repro_no_video, "skip the videos of typical runs");

  std::string figure_name, figure_in, figure_out, figure_x, figure_metric, figure_by;
  CLI::App* figure = app.add_subcommand("figure", "redraw a figure of the paper, or a sweep's, from existing runs");
  figure->add_option("name", figure_name, "fig2, fig3, fig4, or sweep")->required();
  figure->add_option("--in", figure_in,
                     "an earlier gso reproduce's directory (default: outputs/paper), or the sweep's directory");
  figure->add_option("--out", figure_out,
                     "output file base name: writes BASE.png, BASE.svg, BASE.pdf, BASE.gp (a sweep's default: "
                     "IN/figures/METRIC-vs-X[-by-BY])");
  figure->add_option("--x", figure_x, "sweep: the grid key on the x axis");
  figure->add_option("--metric", figure_metric,
                     "sweep: " + gso::store::metricNames(gso::store::batchStatisticMetrics()) +
                         "; after gso analyse barrel also " + gso::store::metricNames(gso::store::barrelMetrics()));
  figure->add_option("--by", figure_by, "sweep: one line per value of this grid key");
  std::vector<std::string> figure_where;
  figure->add_option("--where", figure_where, "sweep: KEY=VALUE, only the cells with this value (repeatable)");

  bool golden_update = false;
  std::string golden_dir;
  CLI::App* golden = app.add_subcommand("golden", "regenerate the renderer's golden images");
  golden->add_flag("--update", golden_update, "write tests/golden/*.png and MESA_VERSION.txt");
  golden->add_option("--dir", golden_dir,
                     "golden directory (default: the source tree's tests/golden, when run from the build directory)");

  // An unknown command is named (CLI11 says only "A subcommand is required").
  if (argc > 1 && argv[1][0] != '-') {
    std::vector<std::string> names;
    for (const CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) names.push_back(sub->get_name());
    if (std::find(names.begin(), names.end(), argv[1]) == names.end()) {
      std::fprintf(stderr, "gso: error: unknown command %s (commands: %s; gso --help)\n",
                   gso::quoteValue(argv[1]).c_str(), fmt::format("{}", fmt::join(names, ", ")).c_str());
      return kExitUserError;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitUserError;
  } catch (const gso::UserError& e) {  // a number flag's own check (integerFlag, realFlag)
    std::fprintf(stderr, "gso: error: %s\n", e.what());
    return kExitUserError;
  }

  try {
    if (*run) return cmdRun(run_flags, run_out, run_video, run_resume);
    if (*render) return cmdRender(render_dir, render_camera, render_out, render_sets);
    if (*reproduce) {
      return cmdReproduce(repro, !repro_no_video);
    }
    if (*figure) return cmdFigure(figure_name, figure_in, figure_out, figure_x, figure_metric, figure_by, figure_where);
    if (*golden) return cmdGolden(golden_update, golden_dir);
    if (*params) return cmdParams(params_flags, params_json);
    if (*columns) return cmdColumns(columns_flags, columns_markdown);
    if (*metrics) {
      std::cout << gso::store::metricsTable(metrics_markdown);
      return 0;
    }
    if (*batch) return cmdBatch(batch, batch_opt, batch_slurm);
    if (*sweep) return cmdSweep(sweep, sweep_opt, sweep_grid, sweep_slurm);
    if (*merge) return cmdMerge(merge_dir);
    if (*analyse) return cmdAnalyse(analyse_what, analyse_dir);
    if (*replay) return cmdReplay(replay_sensors, replay_flags, replay_out);
  } catch (const gso::campaign::IncompleteError& e) {
    std::fprintf(stderr, "gso: %s:\n", e.what());
    const size_t shown = std::min<size_t>(e.missing().size(), 20);
    for (size_t i = 0; i < shown; ++i) {
      const auto& m = e.missing()[i];
      std::fprintf(stderr, "  %s (seed %lld): %s\n", m.dir.c_str(), m.seed, m.reason.c_str());
    }
    if (shown < e.missing().size()) std::fprintf(stderr, "  and %zu more\n", e.missing().size() - shown);
    std::fprintf(stderr, "gso: run the shards that hold them again, then gso merge\n");
    return kExitIncomplete;
  } catch (const gso::UserError& e) {
    std::fprintf(stderr, "gso: error: %s\n", e.what());
    return kExitUserError;
  } catch (const gso::Interrupted& e) {
    // As a shell reports a process the signal ended; what was being written is removed.
    std::fprintf(stderr, "gso: %s; the file being written was removed\n", e.what());
    return 128 + e.signal();
  } catch (const std::bad_alloc&) {
    // Like a full disk, a memory limit is the machine's, not a bug: say so, with what helps.
    std::fprintf(stderr,
                 "gso: error: out of memory (a memory limit such as ulimit -v, or too many --jobs for this "
                 "machine); complete runs are kept, so rerunning with fewer jobs resumes\n");
    return kExitUserError;
  } catch (const gso::render::VideoModuleError& e) {
    std::fprintf(stderr, "gso: error: %s\n", e.what());
    return kExitRenderFailed;
  } catch (const gso::render::GlError& e) {
    std::fprintf(stderr, "gso: error: %s\n", e.what());
    return kExitRenderFailed;
  } catch (const gso::render::VideoEncoderError& e) {
    std::fprintf(stderr, "gso: error: %s\n", e.what());
    return kExitRenderFailed;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gso: internal error: %s\n", e.what());
    return 1;
  }
  return 0;
}
