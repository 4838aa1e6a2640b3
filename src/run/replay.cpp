#include "run/replay.h"

#include <filesystem>
#include <iterator>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "core/error.h"
#include "physics/robot_definition.h"
#include "run/loop.h"
#include "run/record.h"
#include "store/csv.h"
#include "store/provenance.h"

namespace gso::run {

ReplayResult replaySensors(const Scene& scene, const std::string& file, const std::string& out_dir) {
  const SceneParams& p = scene.params;
  store::CsvReader csv(file);
  ReplayResult result;
  // The noisy sensors xn* are what the controller saw when the trace was recorded.
  result.input_columns = csv.find("xn0") >= 0 ? "xn" : "x";
  // The scene's robot says how many sensors and motors the controller has; the file must have exactly the
  // sensors' columns.
  const physics::RobotDefinition robot = physics::defineRobot(p.robot);
  const int n = robot.numSensors();
  const int m = robot.numSliders();
  const std::string robot_name = scene.table.toJson()["robot"]["type"].get<std::string>();
  std::vector<int> xcol;
  for (int i = 0; i < n; ++i) {
    const int c = csv.find(result.input_columns + std::to_string(i));
    if (c < 0) {
      throw UserError(fmt::format("{}:1: no column '{}{}': the scene's robot ({}) has {} sensors, {}0 .. {}{}", file,
                                  result.input_columns, i, robot_name, n, result.input_columns, result.input_columns,
                                  n - 1));
    }
    xcol.push_back(c);
  }
  if (csv.find(result.input_columns + std::to_string(n)) >= 0) {
    throw UserError(fmt::format("{}:1: column '{}{}': the scene's robot ({}) has only {} sensors", file,
                                result.input_columns, n, robot_name, n));
  }
  const int tcol = csv.find("t");
  int rcol = csv.find("r");
  if (rcol < 0) rcol = csv.find("reward");
  result.sensors = n;

  Streams streams(p.seed);
  auto controller = makeController(p, n, m, streams.controller);
  const RecordSchema schema = RecordSchema::replay(n, m, controller->internalColumns());
  ensureWritableDirectory(out_dir);
  const std::filesystem::path dir(out_dir);
  removeOldFile((dir / store::RunRecord::kCompleteFile).string());
  CsvSink trace((dir / store::kTraceFile).string(), schema);

  const double control_dt = p.physics.dt * static_cast<double>(p.physics.control_interval);
  std::vector<double> x(n), y(m), internals(controller->internalNames().size()), row(schema.size());
  while (csv.next()) {
    for (int i = 0; i < n; ++i) x[i] = csv.number(xcol[i], store::NonFinite::Reject);
    const double t =
        tcol >= 0 ? csv.number(tcol, store::NonFinite::Reject) : static_cast<double>(result.steps) * control_dt;
    const double r = rcol >= 0 ? csv.number(rcol, store::NonFinite::Reject) : 0.0;
    controller->step(t, x.data(), r, y.data());
    if (!internals.empty()) controller->internals(internals.data());
    StepRecord record;
    record.t = t;
    record.xn = x.data();
    record.y = y.data();
    record.reward = r;
    record.internals = internals.data();
    schema.flatten(record, row.data());
    trace.write(row.data());
    ++result.steps;
  }
  if (result.steps == 0) throw UserError(file + ": no data rows after the header");
  trace.commit();

  nlohmann::json j;
  j["format"] = store::kReplayFormat;
  j["status"] = "complete";
  j["input"] = {{"file", file}, {"columns", result.input_columns}, {"sensors", n}, {"rows", result.steps}};
  j.update(store::sceneProvenance(scene));
  j["program"] = store::programProvenance();
  writeFileAtomically((dir / store::RunRecord::kCompleteFile).string(), j.dump(2) + "\n");
  return result;
}

}  // namespace gso::run
