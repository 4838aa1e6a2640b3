// Physics-only speed: the Sphere (or Barrel) driven by a sine pattern for 60 simulated minutes, physics
// step 0.01 s, motors updated every second step as in the experiments. Prints the real-time factor of
// each repeat and the median.   Usage: gso_bench_physics [sphere|barrel] [repeats] [max_rotation_per_step]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "physics/robot.h"

int main(int argc, char** argv) {
  gso::physics::RobotParams rp;
  gso::physics::PhysicsParams pp;
  rp.type = argc > 1 ? argv[1] : "sphere";
  const int repeats = argc > 2 ? std::atoi(argv[2]) : 3;
  if (argc > 3) pp.max_rotation_per_step = std::atof(argv[3]);
  const double seconds = 3600.0;
  std::vector<double> rtf;
  for (int rep = 0; rep < repeats; ++rep) {
    gso::Rng rng(1);
    gso::physics::Robot robot(rp, pp, rng);
    const long long steps = std::llround(seconds / pp.dt);
    double y[3] = {0, 0, 0};
    const auto t0 = std::chrono::steady_clock::now();
    for (long long k = 0; k < steps; ++k) {
      if (k % 2 == 0) {
        const double t = k * pp.dt;
        y[0] = 0.8 * std::sin(2 * M_PI * 0.25 * t);
        y[1] = 0.8 * std::sin(2 * M_PI * 0.15 * t + 1.0);
        y[2] = 0.8 * std::sin(2 * M_PI * 0.2 * t + 2.0);
        robot.setMotors(y);
      }
      robot.step();
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const auto o = robot.observe();
    rtf.push_back(seconds / wall);
    std::printf("%s run %d: %.2f s wall for %.0f s simulated, RTF %.0f, %.2f us/step, final |p_xy| %.1f m\n",
                rp.type.c_str(), rep, wall, seconds, seconds / wall, wall / steps * 1e6,
                std::hypot(o.position[0], o.position[1]));
  }
  std::sort(rtf.begin(), rtf.end());
  std::printf("SUMMARY %s physics-only RTF median %.0f (min %.0f, max %.0f)\n", rp.type.c_str(), rtf[rtf.size() / 2],
              rtf.front(), rtf.back());
  return 0;
}
