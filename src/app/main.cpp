// The gso command line. User errors (bad scene, flag or path) print one message and exit 2; a run
// that diverged exits 3; a failure of the renderer or the video encoder exits 4; internal invariant
// failures abort.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "core/error.h"
#include "core/version.h"
#include "experiment/batch.h"
#include "experiment/golden_scenes.h"
#include "experiment/replay.h"
#include "experiment/reproduce.h"
#include "experiment/run.h"
#include "experiment/scenes.h"
#include "experiment/video.h"
#include "render/frame_renderer.h"
#include "render/video_encoder.h"
#include "scene/scene_params.h"

namespace {

namespace fs = std::filesystem;

constexpr int kExitUserError = 2;
constexpr int kExitDiverged = 3;
constexpr int kExitRenderFailed = 4;

// Where gso finds its data: relative to its own executable, so an installed tree can be moved. No source path
// is compiled in; a gso in its build directory finds the source tree through a file CMake writes beside it.
struct Locations {
  fs::path exe_dir;
  fs::path source_tree;  // empty unless this gso runs from its build directory
  fs::path scenes;       // empty when neither layout has one
  std::vector<fs::path> scenes_tried;

  static Locations find() {
    Locations l;
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (ec) return l;
    l.exe_dir = exe.parent_path();
    std::ifstream recorded(l.exe_dir / "gso-source-tree");
    std::string line;
    if (std::getline(recorded, line) && !line.empty() && fs::is_directory(line, ec)) l.source_tree = line;
    l.scenes_tried.push_back((l.exe_dir / GSO_INSTALLED_SCENES_FROM_BIN).lexically_normal());
    if (!l.source_tree.empty()) l.scenes_tried.push_back(l.source_tree / "scenes");
    for (const fs::path& d : l.scenes_tried) {
      if (fs::is_directory(d, ec)) {
        l.scenes = d;
        break;
      }
    }
    return l;
  }

  std::string triedList() const {
    std::string s;
    for (const fs::path& d : scenes_tried) s += (s.empty() ? "" : ", ") + ("'" + d.string() + "'");
    return s.empty() ? "(the executable's path is unknown)" : s;
  }
};

const Locations& locations() {
  static const Locations l = Locations::find();
  return l;
}

// A scene argument that is not an existing file but a bare name ("fig3_speed", "fig3_speed.yaml") names a
// shipped scene. Paths with a directory part go to loadScene as given, which names them when missing.
std::string resolveScene(const std::string& arg) {
  std::error_code ec;
  if (arg.empty() || arg.find('/') != std::string::npos || fs::exists(arg, ec)) return arg;
  const std::string file = fs::path(arg).extension() == ".yaml" ? arg : arg + ".yaml";
  const Locations& l = locations();
  if (l.scenes.empty()) {
    throw gso::UserError("scene '" + arg + "' is not a file, and no scenes directory was found (looked in " +
                         l.triedList() + ")");
  }
  const fs::path shipped = l.scenes / file;
  if (fs::is_regular_file(shipped, ec)) return shipped.string();
  throw gso::UserError("scene '" + arg + "' not found: tried '" + (fs::current_path(ec) / arg).string() + "' and '" +
                       shipped.string() + "'");
}

struct SceneFlags {
  std::string scene;
  std::vector<std::string> sets;
  std::string seed, duration;
};

void addSceneFlags(CLI::App* cmd, SceneFlags& f) {
  cmd->add_option("scene", f.scene, "scene file (YAML), or the name of a shipped scene such as fig3_speed")->required();
  cmd->add_option("--set", f.sets, "override a parameter: key.path=value (repeatable)");
  cmd->add_option("--seed", f.seed, "seed of the run (overrides the scene's seed)");
  cmd->add_option("--duration", f.duration, "simulated time, e.g. 90s, 60m, 1h (overrides the scene's)");
}

std::unique_ptr<gso::Scene> load(const SceneFlags& f) {
  auto scene = gso::experiment::openScene(resolveScene(f.scene), f.sets);
  if (!f.seed.empty()) scene->table.applyValue("seed", f.seed, "--seed");
  if (!f.duration.empty()) scene->table.applyValue("duration", f.duration, "--duration");
  return scene;
}

void reportVideo(const gso::experiment::VideoResult& v) {
  std::fprintf(stderr, "gso: %lld frames (%.1f s of %s video) in %.1f s (%.1f fps) with %s -> %s\n", v.frames,
               v.video_seconds, v.codec.c_str(), v.wall_time, v.frames / std::max(v.wall_time, 1e-9),
               v.renderer.c_str(), v.file.c_str());
}

int cmdRun(const SceneFlags& f, const std::string& out, bool video) {
  const auto scene_ptr = load(f);
  const gso::Scene& scene = *scene_ptr;
  gso::experiment::RunOptions opt;
  opt.out_dir = out.empty() ? "outputs/" + scene.params.name : out;
  opt.progress = true;
  opt.background_trace = true;
  const auto r = gso::experiment::runScene(scene, opt);
  if (!r.ok) {
    std::fprintf(stderr, "gso: %s (details in %s/error.json)\n", r.error.c_str(), opt.out_dir.c_str());
    return kExitDiverged;
  }
  std::fprintf(stderr, "gso: %s: %.0f s simulated in %.2f s (%.0fx real time), mean speed %.3f m/s -> %s\n",
               scene.params.name.c_str(), r.summary.simulated_time, r.summary.wall_time, r.summary.real_time_factor,
               r.summary.mean_speed, opt.out_dir.c_str());
  if (video) {
    // Filmed from the recorded trace, exactly as `gso render` would film it afterwards.
    gso::experiment::VideoOptions vo;
    vo.progress = true;
    reportVideo(gso::experiment::renderRunVideo(opt.out_dir, vo));
  }
  return 0;
}

int cmdRender(const std::string& dir, const std::string& camera, const std::string& out,
              const std::vector<std::string>& sets) {
  gso::experiment::VideoOptions vo;
  vo.out_file = out;
  vo.overrides = sets;
  if (!camera.empty()) vo.overrides.push_back("video.camera=" + camera);
  vo.progress = true;
  reportVideo(gso::experiment::renderRunVideo(dir, vo));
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
  const int n = gso::experiment::updateGoldenImages(dir);
  std::fprintf(stderr, "gso: wrote %d golden images and MESA_VERSION.txt to %s\n", n, dir.c_str());
  return 0;
}

int cmdReplay(const std::string& sensors, const SceneFlags& f, const std::string& out) {
  const auto scene_ptr = load(f);
  const gso::Scene& scene = *scene_ptr;
  const std::string dir = out.empty() ? "outputs/replay-" + scene.params.name : out;
  const auto r = gso::experiment::replaySensors(scene, sensors, dir);
  std::fprintf(stderr, "gso: replayed %lld steps of %d sensors (columns %s*) -> %s\n", r.steps, r.sensors,
               r.input_columns.c_str(), dir.c_str());
  return 0;
}

int cmdBatch(gso::experiment::BatchOptions opt) {
  opt.progress = true;
  opt.scene_file = resolveScene(opt.scene_file);
  const auto r = gso::experiment::runBatch(opt);
  std::fprintf(stderr, "gso: batch %s: %lld complete (%lld kept from before), %lld failed -> %s/summary.csv\n",
               opt.scene_file.c_str(), r.complete, r.skipped_existing, r.failed, opt.out_dir.c_str());
  return r.failed > 0 ? kExitDiverged : 0;
}

int cmdReproduce(gso::experiment::ReproduceOptions o) {
  if (o.scenes_dir.empty()) {
    if (locations().scenes.empty()) {
      throw gso::UserError("gso reproduce: no scenes directory found (looked in " + locations().triedList() +
                           "); pass --scenes DIR");
    }
    o.scenes_dir = locations().scenes.string();
  }
  const long long failed = gso::experiment::reproducePaper(o);
  std::fprintf(stderr, "gso: reproduce: report in %s/report.md and report.html, numbers in %s/summary.json%s\n",
               o.out_dir.c_str(), o.out_dir.c_str(), failed ? " (some runs failed: see the report)" : "");
  return failed > 0 ? kExitDiverged : 0;
}

int cmdColumns(const SceneFlags& f, bool markdown) {
  const auto scene = load(f);
  const auto schema = gso::experiment::traceSchema(*scene);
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

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"gso: guided self-organisation experiments, recorded"};
  app.set_version_flag("--version", std::string(gso::kVersion) + " (" + gso::kGitDescribe + ")");
  app.require_subcommand(1);

  SceneFlags run_flags, params_flags;
  std::string run_out;
  bool run_video = false;
  bool params_json = false;
  CLI::App* run = app.add_subcommand("run", "simulate a scene and write trace.csv and meta.json");
  addSceneFlags(run, run_flags);
  run->add_option("--out", run_out, "run directory (default: outputs/<scene name>)");
  run->add_flag("--video", run_video, "also write RUN_DIR/video.mp4 (settings: video.* keys)");
  CLI::App* params = app.add_subcommand("params", "list every parameter with the value in force");
  addSceneFlags(params, params_flags);
  params->add_flag("--json", params_json, "as JSON");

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

  gso::experiment::BatchOptions batch_opt;
  CLI::App* batch = app.add_subcommand("batch", "run a scene for N seeds on a thread pool; resumable");
  batch->add_option("scene", batch_opt.scene_file, "scene file (YAML), or the name of a shipped scene")->required();
  batch->add_option("--runs", batch_opt.runs, "number of runs (seeds seed0 .. seed0+N-1)")->required();
  batch->add_option("--seed0", batch_opt.seed0, "first seed (default 0)");
  batch->add_option("--jobs", batch_opt.jobs, "worker threads (default: number of cores)");
  batch->add_option("--out", batch_opt.out_dir, "batch directory: run-NNN/, summary.csv, summary.json")->required();
  batch->add_option("--set", batch_opt.overrides, "override a parameter: key.path=value (repeatable)");

  std::string render_dir, render_camera, render_out;
  std::vector<std::string> render_sets;
  CLI::App* render = app.add_subcommand("render", "film a recorded run again without simulating it");
  render->add_option("run_dir", render_dir, "a directory written by gso run")->required();
  render->add_option("--camera", render_camera, "chase, fixed or top (video.camera)");
  render->add_option("--out", render_out, "MP4 file (default: RUN_DIR/video.mp4)");
  render->add_option("--set", render_sets, "override a video parameter: video.key=value (repeatable)");

  gso::experiment::ReproduceOptions repro;
  bool repro_no_video = false;
  CLI::App* reproduce = app.add_subcommand("reproduce", "rerun the paper's experiments; write figures and a report");
  reproduce->add_flag("--quick", repro.quick, "4 + 4 runs of 10 minutes instead of 20 + 20 of 60");
  reproduce->add_option("--jobs", repro.jobs, "worker threads (default: number of cores)");
  reproduce->add_option("--out", repro.out_dir, "output directory (default: outputs/paper)");
  reproduce->add_option("--runs", repro.runs, "runs per group (overrides the scale)");
  reproduce->add_option("--duration", repro.duration, "simulated seconds per Sphere run (overrides the scale)");
  reproduce->add_option("--barrel-duration", repro.barrel_duration, "simulated seconds of the Barrel run");
  reproduce->add_option("--scenes", repro.scenes_dir,
                        "directory of the scene files (default: the installed share/gso/scenes, or the source "
                        "tree's scenes/ when run from the build directory)");
  reproduce->add_flag("--no-video", repro_no_video, "skip the videos of typical runs");

  std::string figure_name, figure_in = "outputs/paper", figure_out;
  CLI::App* figure = app.add_subcommand("figure", "redraw one figure of the paper from existing runs");
  figure->add_option("name", figure_name, "fig2, fig3 or fig4")->required();
  figure->add_option("--in", figure_in, "the directory of an earlier gso reproduce (default: outputs/paper)");
  figure->add_option("--out", figure_out, "output file base name: writes BASE.png, BASE.svg, BASE.gp")->required();

  bool golden_update = false;
  std::string golden_dir;
  CLI::App* golden = app.add_subcommand("golden", "regenerate the renderer's golden images");
  golden->add_flag("--update", golden_update, "write tests/golden/*.png and MESA_VERSION.txt");
  golden->add_option("--dir", golden_dir,
                     "golden directory (default: the source tree's tests/golden, when run from the build directory)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitUserError;
  }

  try {
    if (*run) return cmdRun(run_flags, run_out, run_video);
    if (*render) return cmdRender(render_dir, render_camera, render_out, render_sets);
    if (*reproduce) {
      repro.videos = !repro_no_video;
      return cmdReproduce(repro);
    }
    if (*figure) {
      std::string base = figure_out;
      for (const char* ext : {".png", ".svg", ".pdf"}) {
        if (base.size() > 4 && base.compare(base.size() - 4, 4, ext) == 0) base.resize(base.size() - 4);
      }
      gso::experiment::drawFigure(figure_name, figure_in, base);
      std::fprintf(stderr, "gso: wrote %s.png and %s.svg\n", base.c_str(), base.c_str());
      return 0;
    }
    if (*golden) return cmdGolden(golden_update, golden_dir);
    if (*params) return cmdParams(params_flags, params_json);
    if (*columns) return cmdColumns(columns_flags, columns_markdown);
    if (*batch) return cmdBatch(batch_opt);
    if (*replay) return cmdReplay(replay_sensors, replay_flags, replay_out);
  } catch (const gso::UserError& e) {
    std::fprintf(stderr, "gso: error: %s\n", e.what());
    return kExitUserError;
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
