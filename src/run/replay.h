// `gso replay`: the controller of a scene run open loop on a recorded sensor stream, e.g. the log of a
// real robot, or a gso trace (then it reproduces the run's controller columns exactly).
#pragma once

#include <string>

#include "scene/scene_params.h"

namespace gso::run {

struct ReplayResult {
  long long steps = 0;
  int sensors = 0;
  std::string input_columns;  // "xn" (a gso trace: what its controller saw) or "x"
};

// Reads `sensors_csv` (a header row; columns x0..x(n-1), or xn0.. which take precedence; optional t and
// r or reward), runs the scene's controller on it with the scene's seed, and writes out_dir/trace.csv
// (t, xn*, y*, reward, controller internals) and out_dir/meta.json atomically. No noise is added: the
// stream is taken to be what the controller sees. Throws UserError naming file, line and column for bad input.
ReplayResult replaySensors(const Scene& scene, const std::string& sensors_csv, const std::string& out_dir);

}  // namespace gso::run
