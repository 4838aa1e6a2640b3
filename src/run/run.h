// One run of a scene: the sensorimotor loop between a robot and a controller, recorded to a run
// directory (trace.csv, meta.json). This is the only module that sees both physics and control.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "run/record.h"
#include "scene/scene_params.h"

namespace gso::run {

struct Summary {
  double mean_speed = 0.0;        // [m/s] mean of |v| over control steps
  double std_speed = 0.0;         // [m/s]
  double mean_abs_omega_z = 0.0;  // [rad/s]
  double distance = 0.0;          // [m] path length of the centre (integral of |v_xy| dt)
  double displacement = 0.0;      // [m] straight line from start to end, horizontal
  double simulated_time = 0.0;    // [s]
  double wall_time = 0.0;         // [s] of the simulation loop
  double real_time_factor = 0.0;  // simulated_time / wall_time
  long long physics_steps = 0;
  long long control_steps = 0;
  // The contact at the control steps after the first (physics::ContactObservation of the physics step before):
  // the fraction with no point on the ground, the fraction with a touching point sliding faster than kSlipSpeed,
  // and the friction's mean power.
  double airborne_fraction = 0.0;
  double slip_fraction = 0.0;
  double mean_slip_power = 0.0;  // [W]
  // [s] the start of the first whole minute whose mean |v| exceeds kRollingSpeed (when the robot first rolls), or
  // a negative value when no minute does.
  double first_rolling = -1.0;
  static constexpr double kSlipSpeed = 0.01;      // [m/s]
  static constexpr double kRollingSpeed = 0.5;    // [m/s]
  static constexpr double kRollingWindow = 60.0;  // [s]
};

struct RunOptions {
  std::string out_dir;
  bool progress = false;  // a progress bar on stderr
  // Format trace.csv on a second thread (record.h): for a single run; batches keep every core busy with runs.
  bool background_trace = false;
};

struct RunResult {
  bool ok = false;
  std::string error;  // why it failed (divergence)
  Summary summary;
  std::vector<std::string> removed;  // files of an earlier run found in out_dir and removed first
};

// The columns trace.csv of this scene has: its robot's sensors, motors and sliders, its controller's internals.
RecordSchema traceSchema(const Scene& scene);

// Runs the scene and writes out_dir/trace.csv and out_dir/meta.json, each atomically; meta.json is
// written last, so its presence marks a complete run. A diverging run writes no trace: it writes
// out_dir/error.json with the time and quantity and returns ok = false. Bad parameters throw UserError
// before anything is written.
RunResult runScene(const Scene& scene, const RunOptions& options);

}  // namespace gso::run
