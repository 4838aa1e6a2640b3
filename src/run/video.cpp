#include "run/video.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/interrupt.h"
#include "core/progress.h"
#include "core/quote.h"
#include "physics/robot_definition.h"
#include "run/record.h"
#include "run/scenes.h"
#include "scene/scene_params.h"
#include "store/csv.h"
#include "store/json_file.h"
#include "store/records.h"

namespace gso::run {

namespace {

namespace fs = std::filesystem;

// The columns of trace.csv a video needs, as series over the rows.
struct Recording {
  std::vector<double> t, px, py, pz, qw, qx, qy, qz, speed, omega_z, reward, phi;
  std::vector<std::vector<double>> x, slider;
  bool has_phi = false;
};

Recording readTrace(const fs::path& file, int sensors, int sliders) {
  using namespace column;
  std::vector<std::string> names{kTime, kSpeed, kOmega[2]};
  for (const char* n : kPosition) names.push_back(n);
  for (const char* n : kQuaternion) names.push_back(n);
  for (int i = 0; i < sensors; ++i) names.push_back(sensor(i));
  for (int i = 0; i < sliders; ++i) names.push_back(slider(i));
  auto c = store::readColumns(file.string(), names, {kReward, kPhi}, store::NonFinite::Reject);
  Recording r;
  r.t = c[kTime];
  if (r.t.empty()) throw UserError(file.string() + ": no rows");
  r.px = c[kPosition[0]];
  r.py = c[kPosition[1]];
  r.pz = c[kPosition[2]];
  r.qw = c[kQuaternion[0]];
  r.qx = c[kQuaternion[1]];
  r.qy = c[kQuaternion[2]];
  r.qz = c[kQuaternion[3]];
  r.speed = c[kSpeed];
  r.omega_z = c[kOmega[2]];
  r.has_phi = c.count(kPhi) > 0;
  r.reward = c.count(kReward) ? c[kReward] : std::vector<double>(r.t.size(), 0.0);
  r.phi = r.has_phi ? c[kPhi] : std::vector<double>(r.t.size(), 0.0);
  for (int i = 0; i < sensors; ++i) r.x.push_back(c[sensor(i)]);
  for (int i = 0; i < sliders; ++i) r.slider.push_back(c[slider(i)]);
  // Frames are interpolated between rows by time and drawn from unit quaternions: check both.
  for (size_t i = 0; i < r.t.size(); ++i) {
    if (i > 0 && !(r.t[i] > r.t[i - 1])) {
      throw UserError(fmt::format("{}: data row {}: t = {} s is not after the row before ({} s)", file.string(), i + 1,
                                  r.t[i], r.t[i - 1]));
    }
    const double qn = std::sqrt(r.qw[i] * r.qw[i] + r.qx[i] * r.qx[i] + r.qy[i] * r.qy[i] + r.qz[i] * r.qz[i]);
    if (!(qn > 0.5 && qn < 2.0)) {
      throw UserError(fmt::format("{}: data row {} (t = {} s): the orientation quaternion has length {}, not 1",
                                  file.string(), i + 1, r.t[i], qn));
    }
  }
  return r;
}

// Names and colours `s` and fills it with rows [first, last] of `v` (render::thinSeries keeps the peaks).
void fillSeries(render::Series& s, const char* name, std::array<uint8_t, 3> color, const std::vector<double>& t,
                const std::vector<double>& v, size_t first, size_t last, size_t max_points, bool absolute = false) {
  s.name = name;
  s.color = color;
  render::thinSeries(t, v, first, last, max_points, absolute, s);
}

}  // namespace

namespace {

constexpr double kMaxFrames = 1e6;  // 9 hours at 30 fps

// The frames of filming t_start to t_end; refused beyond kMaxFrames.
long long frameCount(const render::VideoParams& v, double t_start, double t_end) {
  const double frame_count = std::floor((t_end - t_start) * v.fps / v.playback_speed + 1e-9) + 1;
  if (!(frame_count <= kMaxFrames)) {
    throw UserError(
        fmt::format("filming {} s to {} s at {} fps and playback speed {} would take {:.3g} frames, "
                    "more than {:.0f}: set video.start and video.end, or video.playback_speed",
                    t_start, t_end, v.fps, v.playback_speed, frame_count, kMaxFrames));
  }
  return static_cast<long long>(frame_count);
}

}  // namespace

namespace {

// What is filmed: video.start to video.end within what is recorded, from `first` (the first row: output.trace_from
// before the run) to `last` (the last row: the run's duration before the run), and how many frames that takes. A
// video.end past the run's `duration` is refused, as a video.start past its end is; one within the duration but
// after the last row (rows are kept every output.trace_every control steps) films to the last row.
// `recorded` and `rows` name the two in messages ("the run" and "the trace" before it, "the recording" after).
// The renderer's and the encoder's settings are checked first.
struct FilmingWindow {
  double start = 0.0, end = 0.0;  // [s]
  long long frames = 0;
};

FilmingWindow filmingWindow(const render::VideoParams& v, double first, double last, double duration,
                            const char* recorded, const char* rows) {
  render::validate(v.render);
  render::checkVideoSettings(v.fps, v.render.width, v.render.height, v.encoder);
  if (v.end > duration + 1e-9) {
    throw UserError(
        fmt::format("video.end = {} s is after the end of {} ({} s); 0 films to the end", v.end, recorded, duration));
  }
  FilmingWindow w;
  w.end = v.end > 0 ? std::min(v.end, last) : last;
  if (v.start > w.end) {
    throw UserError(fmt::format("video.start = {} s is after the end of {} ({} s)", v.start, recorded, w.end));
  }
  // video.start = 0 films from the first row, which is later than 0 in a trace kept from output.trace_from on.
  if (v.start > 0 && v.start < first - 1e-9) {
    throw UserError(fmt::format("video.start = {} s is before the first row of {} ({} s, output.trace_from)", v.start,
                                rows, first));
  }
  w.start = std::max(v.start, first);
  if (w.end < w.start) {
    throw UserError(
        fmt::format("video.end = {} s is before the first row of {} ({} s, output.trace_from)", v.end, rows, first));
  }
  w.frames = frameCount(v, w.start, w.end);
  return w;
}

}  // namespace

void checkFilming(const SceneParams& p) {
  filmingWindow(p.video, p.output.trace_from, p.duration, p.duration, "the run", "the trace");
}

namespace {

// gso render --out: an MP4 file, in a directory, refused (exit 2) before the video module is loaded.
void checkVideoTarget(const std::string& out_file) {
  if (out_file.empty()) return;  // RUN_DIR/video.mp4
  const fs::path p(out_file);
  if (p.extension() != ".mp4" || p.stem().empty()) {
    throw UserError(
        fmt::format("--out {}: a video is an .mp4 file (gso writes MP4), e.g. --out video.mp4", quoteValue(out_file)));
  }
  std::error_code ec;
  if (fs::is_directory(p, ec)) throw UserError(fmt::format("--out {}: is a directory", quoteValue(out_file)));
}

}  // namespace

VideoResult renderRunVideo(const std::string& run_dir, const VideoOptions& options, const VideoSource& video) {
  const fs::path dir(run_dir);
  checkVideoTarget(options.out_file);
  const fs::path meta_file = dir / store::RunRecord::kCompleteFile;
  // The one check of a run's files against its record: a trace cut short, with rows dropped, or another run's is
  // refused, not filmed.
  const nlohmann::json params = store::requireCompleteRun(dir).params;
  const auto scene = newScene();
  scene->table.loadYamlString(params.dump(), meta_file.string());
  // Filming never changes the run: only video.* keys may be set (robot.type=barrel would draw another robot).
  for (const auto& o : options.overrides) {
    if (o.rfind("video.", 0) != 0) {
      throw UserError(fmt::format("--set '{}': only video.* keys can be set when filming a recorded run", o));
    }
    scene->table.applyOverride(o);
  }
  const SceneParams& p = scene->params;
  const render::VideoParams& v = p.video;
  const nlohmann::json names = scene->table.toJson();

  const physics::RobotDefinition robot = physics::defineRobot(p.robot);
  const int sliders = robot.numSliders();
  GSO_CHECK(robot.numSensors() <= physics::kMaxSensors && sliders <= physics::kMaxSliders,
            "a robot with more sensors or sliders than physics::kMaxSensors, kMaxSliders");
  const Recording rec = readTrace(dir / store::kTraceFile, robot.numSensors(), sliders);

  const render::RenderParams& rp = v.render;
  const FilmingWindow window =
      filmingWindow(v, rec.t.front(), rec.t.back(), p.duration, "the recording", "the recording");
  const double t_start = window.start;
  const long long frames = window.frames;

  const render::VideoApi& api = video();
  auto renderer = api.make_renderer(rp, v.renderer == render::RendererKind::Null);
  VideoResult result;
  result.file = options.out_file.empty() ? (dir / "video.mp4").string() : options.out_file;
  // SIGINT or SIGTERM stops the film between frames: the encoder, unwound unfinished, removes its *.mp4.tmp. The
  // scope outlives the encoder, so a signal during its clean-up waits for it too.
  const InterruptScope interrupt_scope;
  const std::unique_ptr<render::VideoWriter> encoder =
      api.open_video(result.file, v.fps, rp.width, rp.height, v.encoder);
  result.codec = encoder->codec();
  result.renderer = renderer->description();

  const bool spin = p.reward.type == control::RewardParams::Type::Spin;
  const std::string reward_name = names["reward"]["type"].get<std::string>();
  const std::string controller_name = names["controller"]["type"].get<std::string>();
  ProgressBar bar(options.progress && ProgressBar::stderrIsTerminal(), static_cast<double>(frames), "frames");
  render::TrailPoints trail;
  // One colour per sensor: raising physics::kMaxSensors fails to compile here until the palette has as many.
  const std::array<std::array<uint8_t, 3>, 3> colors{{{230, 70, 60}, {70, 190, 90}, {80, 130, 240}}};
  static_assert(colors.size() >= physics::kMaxSensors, "a colour for every sensor a robot may have");
  const size_t max_points = 400;
  const auto t0 = std::chrono::steady_clock::now();
  size_t row = 0;
  for (long long k = 0; k < frames; ++k) {
    stopIfInterrupted();
    const double t = t_start + static_cast<double>(k) * v.playback_speed / v.fps;
    while (row + 1 < rec.t.size() && rec.t[row + 1] <= t) ++row;
    // Interpolate between the trace rows around t: linear in position, normalised linear in orientation.
    const size_t next = std::min(row + 1, rec.t.size() - 1);
    const double span = rec.t[next] - rec.t[row];
    const double a = span > 0 ? std::clamp((t - rec.t[row]) / span, 0.0, 1.0) : 0.0;
    auto lerp = [&](const std::vector<double>& s) { return (1 - a) * s[row] + a * s[next]; };
    Pose pose;
    pose.p = {lerp(rec.px), lerp(rec.py), lerp(rec.pz)};
    const double dot = rec.qw[row] * rec.qw[next] + rec.qx[row] * rec.qx[next] + rec.qy[row] * rec.qy[next] +
                       rec.qz[row] * rec.qz[next];
    const double sign = dot < 0 ? -1.0 : 1.0;
    std::array<double, 4> q{
        (1 - a) * rec.qw[row] + a * sign * rec.qw[next], (1 - a) * rec.qx[row] + a * sign * rec.qx[next],
        (1 - a) * rec.qy[row] + a * sign * rec.qy[next], (1 - a) * rec.qz[row] + a * sign * rec.qz[next]};
    const double qn = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    for (int i = 0; i < 4; ++i) pose.q[i] = q[i] / qn;
    std::array<double, physics::kMaxSliders> slider{};
    for (int i = 0; i < sliders; ++i) slider[i] = lerp(rec.slider[i]);
    const SceneDescription scene_now = physics::describe(robot, pose, slider.data(), t);

    trail.clear();
    if (rp.trail) {
      const double dt_trail = 0.1;
      for (double s = std::max(0.0, t - v.trail_seconds); s <= t; s += dt_trail) {
        const size_t i = static_cast<size_t>(
            std::upper_bound(rec.t.begin(), rec.t.begin() + static_cast<long>(row) + 1, s) - rec.t.begin());
        const size_t j = i == 0 ? 0 : i - 1;
        trail.push_back({rec.px[j], rec.py[j], 0.0});
      }
      trail.push_back({pose.p[0], pose.p[1], 0.0});
    }
    // Rendered here while the encoder thread overlays and encodes the frames before this one.
    render::VideoFrame& frame = encoder->acquire();
    renderer->render(scene_now, trail, frame.image);

    frame.draw_overlay = v.overlay;
    if (v.overlay) {
      render::OverlayData& od = frame.overlay;
      od.t_now = t;
      od.window_s = v.window;
      const std::string reward_text = p.reward.type == control::RewardParams::Type::None
                                          ? "no reward"
                                          : fmt::format("reward ({}): r = {:.3f}", reward_name, lerp(rec.reward));
      od.header = fmt::format("{}   seed {}   {}\nt = {:.2f} s   {}   |v| = {:.2f} m/s", p.name, p.seed,
                              controller_name, t, reward_text, lerp(rec.speed));
      const size_t first = static_cast<size_t>(
          std::lower_bound(rec.t.begin(), rec.t.begin() + static_cast<long>(row) + 1, t - v.window) - rec.t.begin());
      od.charts.resize(rec.has_phi ? 3 : 2);
      render::Chart& sensors = od.charts[0];
      sensors.title = "sensors";
      sensors.y_label = "x_i";
      sensors.y_min = -1.0;
      sensors.y_max = 1.0;
      sensors.series.resize(static_cast<size_t>(robot.numSensors()));
      for (int i = 0; i < robot.numSensors(); ++i) {
        fillSeries(sensors.series[i], fmt::format("x_{}", i + 1).c_str(), colors.at(static_cast<size_t>(i)), rec.t,
                   rec.x[i], first, row, max_points);
      }
      if (rec.has_phi) {
        render::Chart& phi = od.charts[1];
        phi.title = "φ of C";
        phi.y_label = "[rad]";
        phi.series.resize(1);
        fillSeries(phi.series[0], "φ", {240, 200, 60}, rec.t, rec.phi, first, row, max_points);
      }
      render::Chart& motion = od.charts.back();
      motion.title = spin ? "spin" : "speed";
      motion.y_label = spin ? "|ω_z| [rad/s]" : "|v| [m/s]";
      motion.series.resize(1);
      fillSeries(motion.series[0], spin ? "|ω_z|" : "|v|", {240, 240, 240}, rec.t, spin ? rec.omega_z : rec.speed,
                 first, row, max_points, spin);
    }
    encoder->submit(frame);
    if ((k & 7) == 0) bar.update(static_cast<double>(k));
  }
  stopIfInterrupted();  // a signal during the last frame
  encoder->finish();
  bar.finish();
  result.frames = frames;
  result.video_seconds = static_cast<double>(frames) / v.fps;
  result.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace gso::run
