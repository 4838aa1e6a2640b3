#include "run/golden_scenes.h"

#include <Eigen/Geometry>
#include <cmath>

#include "core/atomic_file.h"
#include "core/error.h"
#include "physics/robot_definition.h"
#include "render/golden_data.h"

namespace gso::run {

namespace {

Pose pose(const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
  Pose r;
  r.p = {p.x(), p.y(), p.z()};
  r.q = {q.w(), q.x(), q.y(), q.z()};
  return r;
}

SceneDescription robotAt(const std::string& type, const Pose& body, const std::vector<double>& sliders, double time) {
  physics::RobotParams params;
  params.type = type;
  const physics::RobotDefinition robot = physics::defineRobot(params);
  return physics::describe(robot, body, sliders.data(), time);
}

}  // namespace

SceneDescription goldenSphereScene() {
  const Eigen::Quaterniond q(Eigen::AngleAxisd(35.0 * M_PI / 180.0, Eigen::Vector3d(1.0, 2.0, 0.5).normalized()));
  return robotAt("sphere", pose({0.0, 0.0, 0.5}, q), {-0.20, 0.14, -0.10}, 12.5);
}

SceneDescription goldenBarrelScene() {
  // Body z (the barrel's axis) along world y, then rolled 30 degrees about that axis.
  const Eigen::Quaterniond q = Eigen::AngleAxisd(30.0 * M_PI / 180.0, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitX());
  return robotAt("barrel", pose({0.0, 0.0, 0.5}, q), {-0.22, 0.16}, 7.0);
}

int updateGoldenImages(const std::string& golden_dir, const VideoSource& video_source) {
  using namespace render;
  ensureWritableDirectory(golden_dir);
  const VideoApi& video = video_source();
  auto renderer = video.make_renderer(goldenRenderParams(), false);
  Image img;
  int written = 0;
  auto save = [&](const std::string& name, const Image& image) {
    const std::string path = golden_dir + "/" + name;
    if (!video.write_png(path, image)) throw UserError("cannot write golden image '" + path + "'");
    ++written;
  };
  renderer->render(goldenSphereScene(), goldenTrail(), img);
  save("sphere.png", img);
  renderer->render(goldenBarrelScene(), {}, img);
  save("barrel.png", img);
  Image overlay = goldenOverlayBackground();
  video.draw_overlay(overlay, goldenOverlayData());
  save("overlay.png", overlay);
  writeFileAtomically(golden_dir + "/MESA_VERSION.txt",
                      renderer->description() +
                          "\n# GL_RENDERER | GL_VERSION used for sphere.png and barrel.png; "
                          "regenerate with `gso golden --update` after a Mesa or LLVM upgrade\n");
  return written;
}

}  // namespace gso::run
