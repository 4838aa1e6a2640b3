#include "experiment/run.h"

#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <iterator>
#include <memory>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "control/noise.h"
#include "control/reward.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/rng.h"
#include "core/version.h"
#include "experiment/loop.h"
#include "experiment/progress.h"
#include "physics/robot.h"

namespace gso::experiment {

namespace {

std::string utcNow() {
  const std::time_t now = std::time(nullptr);
  char buf[32];
  std::tm utc{};
  gmtime_r(&now, &utc);  // batch workers call this concurrently; std::gmtime shares one static buffer
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return buf;
}

nlohmann::json provenance(const Scene& scene, const std::string& started_utc) {
  nlohmann::json j;
  j["format"] = "gso-run-1";
  j["scene"] = {{"name", scene.params.name}, {"file", scene.file}};
  j["seed"] = scene.params.seed;
  j["params"] = scene.table.toJson();
  j["program"] = {{"name", "gso"}, {"version", kVersion}, {"git", kGitDescribe}};
  j["started_utc"] = started_utc;
  return j;
}

// Running mean and variance (Welford), so long runs need no stored series.
struct Moments {
  long long n = 0;
  double mean = 0.0, m2 = 0.0;
  void add(double x) {
    ++n;
    const double d = x - mean;
    mean += d / static_cast<double>(n);
    m2 += d * (x - mean);
  }
  double stddev() const { return n > 1 ? std::sqrt(m2 / static_cast<double>(n - 1)) : 0.0; }
};

}  // namespace

RunResult runScene(const Scene& scene, const RunOptions& options) {
  const SceneParams& p = scene.params;
  namespace fs = std::filesystem;

  // Everything that can be refused is checked before the first byte is written.
  Streams streams(p.seed);
  physics::Robot robot(p.robot, p.physics, streams.robot);
  const int n = robot.numSensors(), m = robot.numMotors();
  std::unique_ptr<control::Controller> controller = makeController(p, n, m, streams.controller);
  control::ColoredUniformNoise noise(n, p.noise.strength, p.noise.tau, streams.noise);
  const control::RewardParams reward_params = toControlReward(p);
  control::validate(reward_params);
  const std::vector<std::string> internal_names = controller->internalNames();
  std::vector<double> internals(internal_names.size());
  ensureWritableDirectory(options.out_dir);
  const fs::path dir(options.out_dir);
  for (const char* stale : {"meta.json", "error.json"}) fs::remove(dir / stale);

  AtomicFile trace((dir / "trace.csv").string());
  fmt::memory_buffer buf;
  auto out = std::back_inserter(buf);
  fmt::format_to(out, "t");
  for (int i = 0; i < n; ++i) fmt::format_to(out, ",x{}", i);
  appendControllerHeader(buf, n, m, internal_names);
  fmt::format_to(out, ",pos_x,pos_y,pos_z,quat_w,quat_x,quat_y,quat_z,vel_x,vel_y,vel_z,"
                      "omega_x,omega_y,omega_z,speed");
  for (int i = 0; i < m; ++i) fmt::format_to(out, ",slider{}", i);
  fmt::format_to(out, ",energy\n");

  const double dt = p.physics.dt;
  const long long interval = p.physics.control_interval;
  const long long steps = std::llround(p.duration / dt);
  std::vector<double> x(n), xn(n), y(m, 0.0);
  Moments speed, omega_z;
  Summary s;
  const physics::Observation start = robot.observe();
  double last_xy[2] = {start.position[0], start.position[1]};
  ProgressBar bar(options.progress && ProgressBar::stderrIsTerminal(), p.duration / 60.0, "min");

  RunResult result;
  const std::string started_utc = utcNow();
  const auto t0 = std::chrono::steady_clock::now();
  try {
    for (long long k = 0; k < steps; ++k) {
      if (k % interval == 0) {
        const physics::Observation o = robot.observe();
        robot.sensors(x.data());
        noise.apply(x.data(), xn.data());
        const double r = control::reward(reward_params, o.velocity.data(), o.omega.data());
        controller->step(o.time, xn.data(), r, y.data());
        robot.setMotors(y.data());
        const double v_abs = std::sqrt(o.velocity[0] * o.velocity[0] + o.velocity[1] * o.velocity[1] +
                                   o.velocity[2] * o.velocity[2]);
        speed.add(v_abs);
        omega_z.add(std::abs(o.omega[2]));
        s.distance += std::hypot(o.position[0] - last_xy[0], o.position[1] - last_xy[1]);
        last_xy[0] = o.position[0];
        last_xy[1] = o.position[1];
        if (s.control_steps % p.output.trace_every == 0) {
          fmt::format_to(out, "{}", o.time);
          for (double xi : x) fmt::format_to(out, ",{}", xi);
          appendControllerRow(buf, xn, y, r, *controller, internals);
          for (double c : o.position) fmt::format_to(out, ",{}", c);
          for (double c : o.quaternion) fmt::format_to(out, ",{}", c);
          for (double c : o.velocity) fmt::format_to(out, ",{}", c);
          for (double c : o.omega) fmt::format_to(out, ",{}", c);
          fmt::format_to(out, ",{}", v_abs);
          for (int i = 0; i < m; ++i) fmt::format_to(out, ",{}", o.sliders[i]);
          fmt::format_to(out, ",{}\n", o.energy());
          if (buf.size() > (1 << 20)) {
            trace.stream().write(buf.data(), static_cast<std::streamsize>(buf.size()));
            buf.clear();
          }
        }
        ++s.control_steps;
        if ((s.control_steps & 1023) == 0) bar.update(o.time / 60.0);
      }
      robot.step();
      ++s.physics_steps;
    }
  } catch (const SimulationError& e) {
    bar.finish();
    nlohmann::json j = provenance(scene, started_utc);
    j["status"] = "diverged";
    j["error"] = e.what();
    j["time"] = e.time();
    j["quantity"] = e.quantity();
    writeFileAtomically((dir / "error.json").string(), j.dump(2) + "\n");
    result.error = e.what();
    return result;  // the trace's temporary file is removed by its destructor
  }
  bar.finish();
  s.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const physics::Observation end = robot.observe();
  s.mean_speed = speed.mean;
  s.std_speed = speed.stddev();
  s.mean_abs_omega_z = omega_z.mean;
  s.displacement = std::hypot(end.position[0] - start.position[0], end.position[1] - start.position[1]);
  s.simulated_time = end.time;
  s.real_time_factor = s.wall_time > 0 ? s.simulated_time / s.wall_time : 0.0;

  trace.stream().write(buf.data(), static_cast<std::streamsize>(buf.size()));
  trace.commit();

  nlohmann::json j = provenance(scene, started_utc);
  j["status"] = "complete";
  j["wall_time_s"] = s.wall_time;
  j["summary"] = {{"mean_speed", s.mean_speed},
                  {"std_speed", s.std_speed},
                  {"mean_abs_omega_z", s.mean_abs_omega_z},
                  {"std_abs_omega_z", omega_z.stddev()},
                  {"distance", s.distance},
                  {"displacement", s.displacement},
                  {"simulated_time", s.simulated_time},
                  {"real_time_factor", s.real_time_factor},
                  {"physics_steps", s.physics_steps},
                  {"control_steps", s.control_steps}};
  j["trace"] = {{"file", "trace.csv"}, {"rows", (s.control_steps + p.output.trace_every - 1) / p.output.trace_every}};
  writeFileAtomically((dir / "meta.json").string(), j.dump(2) + "\n");
  result.ok = true;
  result.summary = s;
  return result;
}

}  // namespace gso::experiment
