#include "run/run.h"

#include <algorithm>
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
#include "core/file_digest.h"
#include "core/norm3.h"
#include "core/progress.h"
#include "core/rng.h"
#include "physics/robot.h"
#include "run/loop.h"
#include "run/record.h"
#include "store/provenance.h"
#include "store/records.h"

namespace gso::run {

namespace {

std::string utcNow() {
  const std::time_t now = std::time(nullptr);
  char buf[32];
  std::tm utc{};
  gmtime_r(&now, &utc);  // batch workers call this concurrently; std::gmtime shares one static buffer
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return buf;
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

RecordSchema traceSchema(const Scene& scene) {
  const physics::RobotDefinition robot = physics::defineRobot(scene.params.robot);
  Streams streams(scene.params.seed);
  const auto controller = makeController(scene.params, robot.numSensors(), robot.numSliders(), streams.controller);
  return RecordSchema::run(robot.numSensors(), robot.numSliders(), robot.numSliders(), controller->internalColumns());
}

RunResult runScene(const Scene& scene, const RunOptions& options) {
  const SceneParams& p = scene.params;
  namespace fs = std::filesystem;

  // Everything that can be refused is checked before the first byte is written.
  Streams streams(p.seed);
  physics::Robot robot(p.robot, p.physics, streams.robot);
  const int n = robot.numSensors(), m = robot.numMotors();
  std::unique_ptr<control::Controller> controller = makeController(p, n, m, streams.controller);
  control::ColoredUniformNoise noise(n, p.noise.strength, p.noise.tau, streams.noise);
  const control::RewardParams& reward_params = p.reward;
  control::validate(reward_params);
  const RecordSchema schema = RecordSchema::run(n, m, robot.definition().numSliders(), controller->internalColumns());
  std::vector<double> internals(controller->internalNames().size()), row(schema.size());
  ensureWritableDirectory(options.out_dir);
  const fs::path dir(options.out_dir);
  // A run directory never mixes two runs: whatever an earlier run left goes first, and the caller says so.
  RunResult result;
  for (const char* stale :
       {store::RunRecord::kCompleteFile, store::RunRecord::kDivergedFile, "trace.csv", "trace.csv.tmp", "video.mp4"}) {
    std::error_code ec;
    if (fs::symlink_status(dir / stale, ec).type() == fs::file_type::not_found) continue;
    removeOldFile((dir / stale).string());
    result.removed.push_back(stale);
  }

  CsvSink trace((dir / "trace.csv").string(), schema,
                options.background_trace ? Formatting::Background : Formatting::Inline);

  const double dt = p.physics.dt;
  const long long interval = p.physics.control_interval;
  const long long steps = std::llround(p.duration / dt);
  // The first control step whose time is at or after output.trace_from; rows keep the phase of step 0.
  const long long first_row_step =
      static_cast<long long>(std::ceil(p.output.trace_from / (dt * static_cast<double>(interval)) - 1e-9));
  long long rows = 0;
  std::vector<double> x(n), xn(n), y(m, 0.0);
  Moments speed, omega_z;
  store::RunSummary s;
  double first_rolling = -1.0;  // [s] none yet
  long long airborne = 0, slipping = 0, contact_samples = 0;
  double slip_energy = 0.0;   // [W] the friction's power summed over the control steps after the first
  double window_speed = 0.0;  // |v| summed over the current whole minute, and its control steps
  long long window_steps = 0;
  long long window = 0;  // the current minute's index
  // A minute that ends: the robot first rolls at its start if none has yet and its mean |v| exceeds kRollingSpeed.
  auto closeWindow = [&] {
    if (first_rolling < 0 && window_steps > 0 && window_speed / window_steps > store::kRollingSpeed) {
      first_rolling = static_cast<double>(window) * store::kRollingWindow;
    }
  };
  const physics::Observation start = robot.observe();
  double last_xy[2] = {start.position[0], start.position[1]};
  ProgressBar bar(options.progress && ProgressBar::stderrIsTerminal(), p.duration / 60.0, "min");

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
        const double v_abs = norm3(o.velocity.data());
        speed.add(v_abs);
        omega_z.add(std::abs(o.omega[2]));
        if (k > 0) {  // the contact of the physics step before; at t = 0 there is none yet
          ++contact_samples;
          if (o.contact.points == 0) ++airborne;
          if (o.contact.points > 0 && o.contact.slip_speed > store::kSlipSpeed) ++slipping;
          slip_energy += o.contact.slip_power;
        }
        const long long minute = static_cast<long long>(std::floor(o.time / store::kRollingWindow + 1e-9));
        if (minute != window) {
          closeWindow();
          window = minute;
          window_speed = 0.0;
          window_steps = 0;
        }
        window_speed += v_abs;
        ++window_steps;
        s.distance += std::hypot(o.position[0] - last_xy[0], o.position[1] - last_xy[1]);
        last_xy[0] = o.position[0];
        last_xy[1] = o.position[1];
        if (s.control_steps >= first_row_step && s.control_steps % p.output.trace_every == 0) {
          if (!internals.empty()) controller->internals(internals.data());
          schema.flatten(StepRecord{o.time, x.data(), xn.data(), y.data(), r, internals.data(), &o}, row.data());
          trace.write(row.data());
          ++rows;
        }
        ++s.control_steps;
        if ((s.control_steps & 1023) == 0) bar.update(o.time / 60.0);
      }
      robot.step();
      ++s.physics_steps;
    }
  } catch (const SimulationError& e) {
    bar.finish();
    store::RunRecord record = store::runRecordOf(scene, started_utc);
    record.status = store::RunStatus::Diverged;
    record.error = e.what();
    record.time = e.time();
    record.quantity = e.quantity();
    writeFileAtomically((dir / store::RunRecord::kDivergedFile).string(), record.toJson().dump(2) + "\n");
    result.error = e.what();
    return result;  // the trace's temporary file is removed by its destructor
  }
  bar.finish();
  const double wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const physics::Observation end = robot.observe();
  s.mean_speed = speed.mean;
  s.std_speed = speed.stddev();
  s.mean_abs_omega_z = omega_z.mean;
  s.std_abs_omega_z = omega_z.stddev();
  s.displacement = std::hypot(end.position[0] - start.position[0], end.position[1] - start.position[1]);
  s.simulated_time = end.time;
  // 0 over no sample (a run of one control step), as always.
  const double samples = static_cast<double>(std::max(contact_samples, 1LL));
  s.airborne_fraction = static_cast<double>(airborne) / samples;
  s.slip_fraction = static_cast<double>(slipping) / samples;
  s.mean_slip_power = slip_energy / samples;
  // The last minute counts only when whole.
  if ((window + 1) * store::kRollingWindow <= end.time + 1e-9) closeWindow();
  if (first_rolling >= 0) s.first_rolling_s = first_rolling;
  s.real_time_factor = wall_time > 0 ? s.simulated_time / wall_time : 0.0;

  trace.commit();
  // A trace under its final name stands only with its meta.json: if that cannot be written (a full disk,
  // out of memory), the trace goes too.
  try {
    store::RunRecord record = store::runRecordOf(scene, started_utc);
    record.status = store::RunStatus::Complete;
    record.wall_time_s = wall_time;
    record.summary = s;
    // What a complete run's trace must be, checked before a batch keeps the run (store::checkRun) ...
    const FileDigest digest = trace.digest();
    record.trace = {"trace.csv", rows, digest.bytes, digest.fnv1a64};
    // ... and of the summary, which a batch's summaries are made from: the hash of its compact JSON text.
    record.summary_fnv1a64 = fnv1a64Of(s.toJson().dump());
    writeFileAtomically((dir / store::RunRecord::kCompleteFile).string(), record.toJson().dump(2) + "\n");
  } catch (...) {
    std::error_code ec;
    fs::remove(dir / "trace.csv", ec);
    throw;
  }
  result.ok = true;
  result.summary = s;
  result.wall_time = wall_time;
  return result;
}

}  // namespace gso::run
