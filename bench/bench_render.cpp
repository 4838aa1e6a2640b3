// Frames per second of the renderer at 1280x720 (by default): render only, render + overlay, and render +
// overlay + H.264 encode end to end, each with and without shadows. A sphere rolls along a wavy path.
//   gso_bench_render [--frames 300] [--warmup 30] [--repeats 3] [--width 1280] [--height 720]
//                    [--msaa 4] [--supersample 1] [--out DIR] [--codec avc1] [--preset P] [--crf N]
//                    [--stages 1|2|3] [--shadows 0|1|both]
#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include "physics/robot_definition.h"
#include "render/golden.h"
#include "render/overlay.h"
#include "render/renderers.h"
#include "render/video_encoder.h"

namespace {

using gso::render::Image;

// A deterministic rolling motion: the shell rolls without slipping along a wavy path, masses oscillate.
class RollingSphere {
 public:
  gso::SceneDescription step(double dt) {
    t_ += dt;
    const Eigen::Vector3d p(0.9 * t_, 1.2 * std::sin(0.35 * t_), 0.5);
    const Eigen::Vector3d d = p - last_;
    if (d.norm() > 1e-9) {
      q_ = Eigen::AngleAxisd(d.norm() / 0.5, Eigen::Vector3d::UnitZ().cross(d).normalized()) * q_;
      q_.normalize();
    }
    last_ = p;
    trail_.push_back({p.x(), p.y(), 0.0});
    if (trail_.size() > 240) trail_.erase(trail_.begin());
    gso::Pose pose;
    pose.p = {p.x(), p.y(), p.z()};
    pose.q = {q_.w(), q_.x(), q_.y(), q_.z()};
    for (int i = 0; i < 3; ++i) slider_[i] = 0.2 * std::sin(2 * M_PI * (0.2 + 0.07 * i) * t_ + i);
    const double speed = d.norm() / dt;
    overlay_.t_now = t_;
    overlay_.header = "scene: bench_roll   seed: 1\nt = " + std::to_string(t_).substr(0, 6) +
                      " s   reward: " + std::to_string(speed).substr(0, 5);
    for (int i = 0; i < 3; ++i) {
      overlay_.charts[0].series[i].t.push_back(t_);
      overlay_.charts[0].series[i].v.push_back(slider_[i]);
    }
    overlay_.charts[1].series[0].t.push_back(t_);
    overlay_.charts[1].series[0].v.push_back(std::atan2(d.y(), d.x()));
    overlay_.charts[2].series[0].t.push_back(t_);
    overlay_.charts[2].series[0].v.push_back(speed);
    return gso::physics::describe(robot_, pose, slider_.data(), t_);
  }
  const gso::render::TrailPoints& trail() const { return trail_; }
  const gso::render::OverlayData& overlay() const { return overlay_; }

  RollingSphere() {
    overlay_ = gso::render::goldenOverlayData();
    for (auto& c : overlay_.charts) {
      for (auto& s : c.series) {
        s.t.clear();
        s.v.clear();
      }
    }
  }

 private:
  gso::physics::RobotDefinition robot_ = gso::physics::defineRobot(gso::physics::RobotParams{});
  double t_ = 0.0;
  Eigen::Vector3d last_{0, 0, 0.5};
  Eigen::Quaterniond q_ = Eigen::Quaterniond::Identity();
  std::array<double, 3> slider_{};
  gso::render::TrailPoints trail_;
  gso::render::OverlayData overlay_;
};

struct Options {
  int frames = 300, warmup = 30, repeats = 3, width = 1280, height = 720, msaa = 4, supersample = 1;
  int stages = 3;        // 1: render only, 2: and overlay, 3: and encode
  int shadows_from = 0;  // --shadows 0 / 1 / both
  int shadows_to = 1;
  std::string out = "/tmp";
  gso::render::EncoderParams encoder;
};

double runOnce(const Options& o, bool shadows, int mode, std::string* codec_used) {
  gso::render::RenderParams p;
  p.width = o.width;
  p.height = o.height;
  p.shadows = shadows;
  p.msaa = o.msaa;
  p.supersample = o.supersample;
  auto renderer = gso::render::makeRenderer(p);
  RollingSphere sim;
  Image frame;
  const double dt = 1.0 / 30.0;
  for (int i = 0; i < o.warmup; ++i) renderer->render(sim.step(dt), sim.trail(), frame);
  std::unique_ptr<gso::render::VideoEncoder> enc;
  const auto start = std::chrono::steady_clock::now();
  if (mode == 2) {
    enc = std::make_unique<gso::render::VideoEncoder>(o.out + "/gso_bench_render.mp4", 30.0, o.width, o.height,
                                                      o.encoder);
    *codec_used = enc->codec();
  }
  for (int i = 0; i < o.frames; ++i) {
    renderer->render(sim.step(dt), sim.trail(), frame);
    if (mode >= 1) gso::render::drawOverlay(frame, sim.overlay());
    if (enc) enc->push(frame);
  }
  if (enc) enc->finish();
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return o.frames / s;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--frames")
      o.frames = std::atoi(v.c_str());
    else if (k == "--warmup")
      o.warmup = std::atoi(v.c_str());
    else if (k == "--repeats")
      o.repeats = std::atoi(v.c_str());
    else if (k == "--width")
      o.width = std::atoi(v.c_str());
    else if (k == "--height")
      o.height = std::atoi(v.c_str());
    else if (k == "--msaa")
      o.msaa = std::atoi(v.c_str());
    else if (k == "--supersample")
      o.supersample = std::atoi(v.c_str());
    else if (k == "--stages")
      o.stages = std::atoi(v.c_str());
    else if (k == "--shadows") {
      o.shadows_from = v == "1" ? 1 : 0;
      o.shadows_to = v == "0" ? 0 : 1;
    } else if (k == "--out")
      o.out = v;
    else if (k == "--codec")
      o.encoder.codec = v == "mp4v" ? gso::render::Codec::Mp4v : gso::render::Codec::Avc1;
    else if (k == "--preset")
      o.encoder.preset = v;
    else if (k == "--crf")
      o.encoder.crf = std::atoi(v.c_str());
    else {
      std::fprintf(stderr, "unknown option %s\n", k.c_str());
      return 2;
    }
  }
  try {
    const char* modes[] = {"render", "render+overlay", "render+overlay+encode"};
    std::printf("%dx%d, msaa %d, supersample %d, %d frames after %d warm-up, median of %d\n", o.width, o.height, o.msaa,
                o.supersample, o.frames, o.warmup, o.repeats);
    for (int shadows = o.shadows_from; shadows <= o.shadows_to; ++shadows) {
      for (int mode = 0; mode < o.stages; ++mode) {
        std::vector<double> fps;
        std::string codec;
        for (int r = 0; r < o.repeats; ++r) fps.push_back(runOnce(o, shadows != 0, mode, &codec));
        std::sort(fps.begin(), fps.end());
        std::printf("%-8s %-24s %7.1f fps  [%.1f - %.1f]%s\n", shadows ? "shadows" : "no-shad", modes[mode],
                    fps[fps.size() / 2], fps.front(), fps.back(), codec.empty() ? "" : (" " + codec).c_str());
        std::fflush(stdout);
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gso_bench_render: %s\n", e.what());
    return 1;
  }
  return 0;
}
