// The paper's closed loop on ODE 0.16's April-2007 Sphere (ode_sphere.h): gso's own controller, sensor noise and
// reward, built from a gso scene file and seed exactly as `gso run` builds them (run/loop.h: the same streams, the
// same controller), so that a run here and a gso run of the same scene and seed differ only in the physics engine
// (bench/ode-closed-loop, docs/model.md §3, "The closed loop against ODE"). The sliders count as the scene's
// robot.slider_sign says (the shell as ODE's body 1 for shell_minus_mass, as the original); the start is the
// scene's orientation (at rest on the ground, the random one drawn from the robot stream as gso draws it). ODE runs
// at --dt (default the original's 0.01 s), the controller at the scene's control period. The scene's physics keys
// (contact, servo) are not read: ODE has the April-2007 ones.
//
// `run` prints one line per run, the measures gso's run summary has under the same names (store/metrics.h):
//   RESULT|ode|seed=S|mean_speed=...|mean_abs_omega_z=...|spin_fraction=...|first_rolling_s=...|
//   airborne_fraction=...|max_contact_depth=...
// `table` reads three gso batches (unguided, speed-guided, spin-guided: their runs' meta.json) and the three files
// of RESULT lines of the same scenes and seeds, and prints the Markdown table of docs/model.md: each measure's mean
// and standard deviation per engine and group, Welch's p of gso against ODE, and each engine's guidance ratios.
//   usage: gso_ode_closed_loop run SCENE SEED0 RUNS [--dt DT] [key=value ...]
//          gso_ode_closed_loop table GSO_UNGUIDED GSO_SPEED GSO_SPIN ODE_UNGUIDED ODE_SPEED ODE_SPIN
#include <fmt/format.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "control/noise.h"
#include "control/reward.h"
#include "core/norm3.h"
#include "manoeuvres.h"
#include "ode_sphere.h"
#include "physics/robot_definition.h"
#include "run/loop.h"
#include "scene/scene_params.h"
#include "store/first_rolling.h"
#include "store/metrics.h"
#include "store/records.h"
#include "store/stats.h"

namespace {

using namespace ode_check;

struct Measures {
  double mean_speed = 0, mean_abs_omega_z = 0, spin_fraction = 0, first_rolling_s = -1, airborne_fraction = 0,
         max_contact_depth = 0;
};

Measures runOne(const gso::Scene& scene, double dt) {
  const gso::SceneParams& p = scene.params;
  gso::run::Streams streams(p.seed);
  const gso::physics::RobotDefinition def = gso::physics::defineRobot(p.robot);
  if (def.type != "sphere" || def.numSliders() != 3) throw std::runtime_error("the ODE check has the Sphere only");
  OdeSphere sphere(dt, p.robot.slider_sign == gso::physics::SliderSign::MassMinusShell);
  if (p.robot.initial_orientation == gso::physics::InitialOrientation::Random) {
    sphere.setInitialRotation(def.random_orientation(streams.robot));
  }
  sphere.reset(false);
  const int n = 3, m = 3;
  auto controller = gso::run::makeController(p, n, m, streams.controller);
  gso::control::ColoredUniformNoise noise(n, p.noise.strength, p.noise.tau, streams.noise);
  const double period = p.physics.dt * static_cast<double>(p.physics.control_interval);
  const long long interval = std::max(1LL, std::llround(period / dt));
  const long long steps = std::llround(p.duration / dt);

  Measures r;
  double x[3], xn[3], y[3] = {0, 0, 0};
  long long control_steps = 0, spinning = 0, airborne = 0, contact_samples = 0;
  double speed_sum = 0, spin_sum = 0;
  gso::store::FirstRolling first_rolling;
  StepState s;  // the state the pending control step senses (at t = 0: at rest, no contact yet)
  for (long long k = 0; k < steps; ++k) {
    if (k % interval == 0) {
      const double t = static_cast<double>(k) * dt;
      sphere.sensors(x);
      noise.apply(x, xn);
      const double reward = gso::control::reward(p.reward, s.velocity.data(), s.omega.data());
      controller->step(t, xn, reward, y);
      std::array<double, 3> targets{};
      for (int i = 0; i < m; ++i) targets[i] = std::clamp(y[i], -1.0, 1.0) * def.travel;
      sphere.setTargets(targets);
      const double v_abs = gso::norm3(s.velocity.data());
      speed_sum += v_abs;
      spin_sum += std::abs(s.omega[2]);
      if (std::abs(s.omega[2]) > gso::store::kSpinningSpeed) ++spinning;
      if (k > 0) {
        ++contact_samples;
        if (!s.touching) ++airborne;
      }
      first_rolling.add(t, v_abs);
      ++control_steps;
    }
    s = sphere.step();
    r.max_contact_depth = std::max(r.max_contact_depth, s.depth);
    if (!std::isfinite(s.energy)) throw std::runtime_error("the ODE Sphere diverged at t = " + std::to_string(k * dt));
  }
  r.first_rolling_s = first_rolling.result(static_cast<double>(steps) * dt).value_or(-1.0);
  const double c = static_cast<double>(std::max(control_steps, 1LL));
  r.mean_speed = speed_sum / c;
  r.mean_abs_omega_z = spin_sum / c;
  r.spin_fraction = static_cast<double>(spinning) / c;
  r.airborne_fraction = static_cast<double>(airborne) / static_cast<double>(std::max(contact_samples, 1LL));
  return r;
}

// The table's measures, in its order; first_rolling_s counts a run that never rolled as its duration.
const std::vector<gso::store::Metric> kMeasures{
    gso::store::Metric::MeanSpeed,    gso::store::Metric::MeanAbsOmegaZ,    gso::store::Metric::SpinFraction,
    gso::store::Metric::FirstRolling, gso::store::Metric::AirborneFraction, gso::store::Metric::MaxContactDepth};

using Group = std::map<std::string, std::vector<double>>;  // metric name -> one value per run, in seed order

Group readGso(const std::filesystem::path& batch) {
  Group g;
  std::vector<std::filesystem::path> runs;
  for (const auto& e : std::filesystem::directory_iterator(batch)) {
    if (e.is_directory() && e.path().filename().string().rfind("run-", 0) == 0) runs.push_back(e.path());
  }
  std::sort(runs.begin(), runs.end());
  if (runs.empty()) throw std::runtime_error("no runs in '" + batch.string() + "'");
  for (const auto& run : runs) {
    const gso::store::RunRecord r = gso::store::RunRecord::read(run / gso::store::RunRecord::kCompleteFile);
    for (const gso::store::Metric m : kMeasures) {
      double v = r.summary.value(m);
      if (m == gso::store::Metric::FirstRolling && std::isnan(v)) v = r.summary.simulated_time;
      if (std::isnan(v)) throw std::runtime_error(run.string() + " has no " + gso::store::metricName(m));
      g[gso::store::metricName(m)].push_back(v);
    }
    g["duration"].push_back(r.summary.simulated_time);
  }
  return g;
}

Group readOde(const std::filesystem::path& file, const Group& gso_group) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot read '" + file.string() + "'");
  Group g;
  std::string line;
  size_t n = 0;
  while (std::getline(in, line)) {
    if (line.rfind("RESULT|ode|", 0) != 0) continue;
    std::map<std::string, double> kv;
    size_t pos = 0;
    while ((pos = line.find('|', pos)) != std::string::npos) {
      const size_t end = line.find('|', pos + 1);
      const std::string field = line.substr(pos + 1, end == std::string::npos ? std::string::npos : end - pos - 1);
      const size_t eq = field.find('=');
      if (eq != std::string::npos) kv[field.substr(0, eq)] = std::stod(field.substr(eq + 1));
      pos = pos + 1;
    }
    for (const gso::store::Metric m : kMeasures) {
      const std::string name = gso::store::metricName(m);
      double v = kv.at(name);
      if (m == gso::store::Metric::FirstRolling && v < 0) v = gso_group.at("duration").at(n);
      g[name].push_back(v);
    }
    ++n;
  }
  if (n != gso_group.at("duration").size()) {
    throw std::runtime_error(
        fmt::format("'{}' has {} runs, the gso batch {}", file.string(), n, gso_group.at("duration").size()));
  }
  return g;
}

std::string cell(const std::vector<double>& v, int digits) {
  const gso::store::SampleStats s = gso::store::describe(v);
  return fmt::format("{:.{}f} ± {:.{}f}", s.mean, digits, s.std, digits);
}

std::string pValue(double p) { return p < 1e-4 ? "< 1e-4" : fmt::format("{:.2g}", p); }

int table(char** paths) {
  const char* names[3] = {"unguided", "speed-guided", "spin-guided"};
  Group gso_groups[3], ode_groups[3];
  for (int i = 0; i < 3; ++i) {
    gso_groups[i] = readGso(paths[i]);
    ode_groups[i] = readOde(paths[3 + i], gso_groups[i]);
  }
  std::printf("| measure | group | gso | ODE | p (gso vs ODE) |\n|---|---|---|---|---|\n");
  for (const gso::store::Metric m : kMeasures) {
    const gso::store::MetricInfo& info = gso::store::metricInfo(m);
    const int digits = m == gso::store::Metric::FirstRolling ? 0 : m == gso::store::Metric::MaxContactDepth ? 4 : 3;
    for (int i = 0; i < 3; ++i) {
      const auto& a = gso_groups[i].at(info.name);
      const auto& b = ode_groups[i].at(info.name);
      std::printf("| %s [%s] | %s | %s | %s | %s |\n", info.name, info.unit, names[i], cell(a, digits).c_str(),
                  cell(b, digits).c_str(), pValue(gso::store::compare(a, b).p).c_str());
    }
  }
  std::printf("\n| guidance ratio | gso | p | ODE | p |\n|---|---|---|---|---|\n");
  const struct {
    const char* name;
    int group;
    gso::store::Metric metric;
  } ratios[2] = {{"speed: mean |v|, speed-guided / unguided", 1, gso::store::Metric::MeanSpeed},
                 {"spin: mean |ω_z|, spin-guided / unguided", 2, gso::store::Metric::MeanAbsOmegaZ}};
  for (const auto& r : ratios) {
    const std::string name = gso::store::metricName(r.metric);
    const auto cg = gso::store::compare(gso_groups[r.group].at(name), gso_groups[0].at(name));
    const auto co = gso::store::compare(ode_groups[r.group].at(name), ode_groups[0].at(name));
    std::printf("| %s | %.2f× | %s | %.2f× | %s |\n", r.name, cg.ratio, pValue(cg.p).c_str(), co.ratio,
                pValue(co.p).c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "";
  try {
    if (mode == "table" && argc == 8) return table(argv + 2);
    if (mode != "run" || argc < 5) {
      std::fprintf(
          stderr,
          "usage: gso_ode_closed_loop run SCENE SEED0 RUNS [--dt DT] [key=value ...]\n"
          "       gso_ode_closed_loop table GSO_UNGUIDED GSO_SPEED GSO_SPIN ODE_UNGUIDED ODE_SPEED ODE_SPIN\n");
      return 2;
    }
    const std::string file = argv[2];
    const long long seed0 = std::atoll(argv[3]);
    const int runs = std::atoi(argv[4]);
    double dt = kDt;
    std::vector<std::string> overrides;
    for (int a = 5; a < argc; ++a) {
      const std::string arg = argv[a];
      if (arg == "--dt" && a + 1 < argc) {
        dt = std::atof(argv[++a]);
      } else {
        overrides.push_back(arg);
      }
    }
    if (!(dt > 0.0 && dt <= 0.05) || runs < 1 || seed0 < 0) {
      std::fprintf(stderr, "gso_ode_closed_loop: need RUNS >= 1, SEED0 >= 0 and a step in (0, 0.05] s\n");
      return 2;
    }
    for (int i = 0; i < runs; ++i) {
      gso::Scene scene(gso::physics::robotTypes());
      std::vector<std::string> o = overrides;
      o.push_back("seed=" + std::to_string(seed0 + i));
      gso::loadScene(scene, file, o);
      const Measures r = runOne(scene, dt);
      std::printf(
          "RESULT|ode|seed=%lld|mean_speed=%.6g|mean_abs_omega_z=%.6g|spin_fraction=%.6g|first_rolling_s=%.6g|"
          "airborne_fraction=%.6g|max_contact_depth=%.6g\n",
          seed0 + i, r.mean_speed, r.mean_abs_omega_z, r.spin_fraction, r.first_rolling_s, r.airborne_fraction,
          r.max_contact_depth);
      std::fflush(stdout);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gso_ode_closed_loop: %s\n", e.what());
    return 2;
  }
  return 0;
}
