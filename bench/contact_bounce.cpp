// The normal contact as an oscillator: the Sphere with its masses welded at the centre (robot.range 0, servo
// off) rests at its sinking depth and is given v_z = 0.05 m/s upward; it stays in contact and rings at the
// contact's spring and damper. Measured from the peaks of z over 4 s: the amplitude's decay rate and the
// frequency, beside the continuous-time values of the spring-damper (k, c) carrying the robot's mass m,
// sigma = c / 2m and omega_d = sqrt(k/m - sigma^2). A step-consistent contact gives the same at any dt.
//   usage: gso_bench_contact_bounce [key=value ...]     e.g. physics.contact.preset=ode_foam_2007_04 physics.dt=0.005
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "core/rng.h"
#include "physics/robot.h"
#include "physics/robot_definition.h"
#include "physics/robot_probe.h"
#include "scene/scene_params.h"

int main(int argc, char** argv) {
  try {
    std::vector<std::string> o{"robot.range=0", "robot.servo.enabled=false", "physics.contact.rolling_friction=0"};
    o.insert(o.end(), argv + 1, argv + argc);
    gso::Scene scene(gso::physics::robotTypes());
    gso::loadScene(scene, "", o);
    gso::Rng rng(0);
    gso::physics::Robot robot(scene.params.robot, scene.params.physics, rng);
    const double dt = scene.params.physics.dt;
    const double k = scene.params.physics.contact.stiffness, c = scene.params.physics.contact.damping;
    const double m = scene.params.robot.shell_mass + 3 * scene.params.robot.mass;
    const double z0 = robot.observe().position[2];
    gso::physics::RobotProbe(robot).setShellVelocity({0, 0, 0.05}, {0, 0, 0});
    std::vector<double> peak_t, peak_a;
    double prev2 = z0, prev = z0;
    bool lifted = false;
    for (int i = 1; i * dt <= 4.0 + 1e-9; ++i) {
      robot.step();
      const gso::physics::Observation ob = robot.observe();
      if (ob.contact.points == 0) lifted = true;
      const double z = ob.position[2];
      if (prev > prev2 && prev >= z && prev - z0 > 1e-7) {  // a maximum of z at the previous step
        peak_t.push_back((i - 1) * dt);
        peak_a.push_back(prev - z0);
      }
      prev2 = prev;
      prev = z;
    }
    const double sigma = c / (2 * m), omega_d = std::sqrt(k / m - sigma * sigma);
    std::printf("dt %g s, k %g N/m, c %g N s/m, m %g kg%s\n", dt, k, c, m, lifted ? " (lifted off: not linear)" : "");
    std::printf("continuous: decay rate %.4f 1/s, frequency %.4f rad/s\n", sigma, omega_d);
    if (peak_t.size() < 3) {
      std::printf("measured: fewer than 3 peaks\n");
      return 0;
    }
    const size_t n = peak_t.size() - 1;
    const double rate = std::log(peak_a[0] / peak_a[n]) / (peak_t[n] - peak_t[0]);
    const double freq = 2 * M_PI * static_cast<double>(n) / (peak_t[n] - peak_t[0]);
    std::printf(
        "measured:   decay rate %.4f 1/s, frequency %.4f rad/s (%zu peaks; the step's share of the decay %.4f 1/s)\n",
        rate, freq, peak_t.size(), rate - sigma);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gso_bench_contact_bounce: %s\n", e.what());
    return 2;
  }
  return 0;
}
