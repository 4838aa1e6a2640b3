// One run of a scene: the sensorimotor loop between a robot and a controller, recorded to a run
// directory (trace.csv, meta.json). This is the only module that sees both physics and control.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "run/record.h"
#include "scene/scene_params.h"
#include "store/records.h"

namespace gso::physics {
struct RobotDefinition;
}  // namespace gso::physics

namespace gso::run {

struct RunOptions {
  std::string out_dir;
  bool progress = false;  // a progress bar on stderr
  // Format trace.csv on a second thread (record.h): for a single run; batches keep every core busy with runs.
  bool background_trace = false;
  // Take the run's lock (store::runLockPath of out_dir's parent and name, the lock a batch takes for its runs) for
  // as long as the run is open, and refuse to start when another process holds it. false only for a caller that
  // holds that lock already (a batch).
  bool lock = true;
  // Continue the run from the checkpoint in out_dir (checkpoint.bin, output.checkpoint_every) instead of starting
  // it: the run's state and its trace.csv.tmp as far as the checkpoint. Throws UserError naming why when there is
  // none or it is not this run's (other parameters, another gso), the directory untouched.
  bool resume = false;
  // Start the run from `start_state`, a snapshot (Session::snapshot) of a run of the same scene, seed and parameters
  // in the directory `branch_from`, instead of from t = 0: a branch. The trace's rows up to the snapshot are copied
  // from there (the trace.csv.tmp of a run still open, or the trace.csv of a finished one; checked by the
  // snapshot's size and hash of them), and the run goes on from the snapshot's state. With the same motors after it
  // the branch is the run never branched, to the bit. Throws UserError naming why when the snapshot is another
  // run's or that directory holds no trace with its rows, before anything is made.
  std::string start_state;
  std::string branch_from;
};

// The file a run's checkpoints are written to, in its directory.
inline constexpr const char* kCheckpointFile = "checkpoint.bin";

struct RunResult {
  bool ok = false;
  std::string error;                 // why it failed (divergence)
  store::RunSummary summary;         // the metrics of store/metrics.h
  double wall_time = 0.0;            // [s] of the simulation loop
  std::vector<std::string> removed;  // files of an earlier run found in out_dir and removed first
};

// Who sets the motors: the scene's controller, or a caller from outside (a Python controller: gso.Simulation).
enum class Driver { Scene, External };

// The columns trace.csv of this scene has: its robot's sensors, motors and sliders, and (driven by the scene's
// controller) the controller's internals.
RecordSchema traceSchema(const Scene& scene, Driver driver = Driver::Scene);

// A run one control step at a time: runScene's loop, which it runs, opened for a caller that sets the motors
// itself (Driver::External). Each step takes the pending control step's sensors (observed, and with the scene's
// noise as a controller sees them) and reward, sets the motors (the controller's, or the given ones, clipped to
// [-1, 1] by the robot), records its row and runs the physics steps to the next control step. finish() writes
// meta.json (marked "driver": "external" when driven from outside) as a run's, so `gso render` films it. A
// diverged session writes error.json and is done; one destroyed without finish() leaves no trace.
class Session {
 public:
  // Throws UserError for bad parameters before anything is written.
  Session(const Scene& scene, const RunOptions& options, Driver driver);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  int numSensors() const;
  int numMotors() const;
  // Simulated to the scene's duration, or diverged.
  bool done() const;
  bool diverged() const;
  const std::string& error() const;  // why it diverged
  // The pending control step; once done, the state the run ends in (not after a divergence).
  double time() const;  // [s]
  double reward() const;
  const std::vector<double>& sensors() const;      // x
  const std::vector<double>& seenSensors() const;  // xn: x with the scene's sensor noise
  const physics::Observation& observation() const;
  const physics::RobotDefinition& robot() const;  // what the robot is (its sliders, its picture)
  // One control step: `motors` (numMotors() values) for Driver::External; nullptr for the scene's controller.
  void step(const double* motors);
  // Writes meta.json (or returns the divergence) and ends the session; a session may finish before it is done.
  RunResult finish();
  // The run's whole state at the pending control step, as a checkpoint holds it (output.checkpoint_every), and the
  // way back to it: restore() takes the run back to a snapshot of this run (its trace to the rows then, its summary's
  // accumulators, the robot, the controller, the noise), so the steps after it are the steps after the snapshot
  // was taken, to the bit. A snapshot of another run or of a step since undone is refused (UserError) and changes
  // nothing.
  std::string snapshot();
  void restore(std::string_view bytes);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Runs the scene and writes out_dir/trace.csv and out_dir/meta.json, each atomically; meta.json is
// written last, so its presence marks a complete run. A diverging run writes no trace: it writes
// out_dir/error.json with the time and quantity and returns ok = false. Bad parameters throw UserError
// before anything is written.
RunResult runScene(const Scene& scene, const RunOptions& options);
// The scene's controller stepping an open session (of `scene`, opened with `options`) to its end, then finish().
RunResult runToEnd(Session& session, const Scene& scene, const RunOptions& options);

}  // namespace gso::run
