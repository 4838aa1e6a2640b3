// One run of a scene: the sensorimotor loop between a robot and a controller, recorded to a run
// directory (trace.csv, meta.json). This is the only module that sees both physics and control.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "run/record.h"
#include "scene/scene_params.h"
#include "store/records.h"

namespace gso::run {

struct RunOptions {
  std::string out_dir;
  bool progress = false;  // a progress bar on stderr
  // Format trace.csv on a second thread (record.h): for a single run; batches keep every core busy with runs.
  bool background_trace = false;
};

struct RunResult {
  bool ok = false;
  std::string error;                 // why it failed (divergence)
  store::RunSummary summary;         // the metrics of store/metrics.h
  double wall_time = 0.0;            // [s] of the simulation loop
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
