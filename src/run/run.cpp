#include "run/run.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <optional>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "control/noise.h"
#include "control/reward.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/file_digest.h"
#include "core/file_lock.h"
#include "core/norm3.h"
#include "core/progress.h"
#include "core/quote.h"
#include "core/rng.h"
#include "core/state_io.h"
#include "physics/robot.h"
#include "render/video_writer.h"
#include "run/loop.h"
#include "run/record.h"
#include "store/first_rolling.h"
#include "store/provenance.h"
#include "store/records.h"
#include "store/run_dirs.h"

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
  void save(StateWriter& w) const {
    w.i64(n);
    w.f64(mean);
    w.f64(m2);
  }
  void load(StateReader& r) {
    n = r.i64();
    mean = r.f64();
    m2 = r.f64();
  }
};

constexpr const char* kCheckpointFormat = "gso-run-checkpoint-1";

// The lock a run directory DIR/NAME is written under, DIR/.locks/NAME (the path a batch DIR locks its run NAME by),
// taken without waiting; where DIR is not writable (a run directory at the top of a read-only tree, where no batch
// can be either), DIR/NAME/.lock. Throws UserError naming the directory when another process holds it.
std::unique_ptr<FileLock> lockRunDirectory(const std::string& out_dir) {
  namespace fs = std::filesystem;
  fs::path dir = fs::absolute(fs::path(out_dir)).lexically_normal();
  if (dir.filename().empty()) dir = dir.parent_path();
  const fs::path parent = dir.parent_path();
  std::string path = store::runLockPath(parent.string(), dir.filename().string());
  std::unique_ptr<FileLock> lock;
  try {
    ensureWritableDirectory((parent / store::kLockDir).string());
    lock = std::make_unique<FileLock>(path);
  } catch (const UserError&) {
    path = (dir / ".lock").string();
    lock = std::make_unique<FileLock>(path);
  }
  if (!lock->locked()) {
    throw UserError(
        fmt::format("{} is being written by another run (its lock {} is held): wait for that run to end, "
                    "or give another output directory",
                    quoteValue(out_dir), quoteValue(path)));
  }
  return lock;
}

// The temporaries of a checkpoint write a killed run left (writeFileAtomically's checkpoint.bin.PID.N.tmp): gso's
// own, removed without a word.
void removeCheckpointLeftovers(const std::filesystem::path& dir) {
  std::error_code ec;
  const std::string prefix = std::string(kCheckpointFile) + ".";
  for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.rfind(prefix, 0) == 0 && name.size() > 4 && name.compare(name.size() - 4, 4, ".tmp") == 0) {
      std::error_code remove_ec;
      std::filesystem::remove(it->path(), remove_ec);
    }
  }
}

}  // namespace

RecordSchema traceSchema(const Scene& scene, Driver driver) {
  const physics::RobotDefinition robot = physics::defineRobot(scene.params.robot);
  if (driver == Driver::External)
    return RecordSchema::run(robot.numSensors(), robot.numSliders(), robot.numSliders(), {});
  Streams streams(scene.params.seed);
  const auto controller = makeController(scene.params, robot.numSensors(), robot.numSliders(), streams.controller);
  return RecordSchema::run(robot.numSensors(), robot.numSliders(), robot.numSliders(), controller->internalColumns());
}

// The loop of runScene, one control interval at a time: the state between control steps, and what the summary
// accumulates over them.
struct Session::Impl {
  const Scene& scene;
  const SceneParams& p;
  Driver driver;
  Streams streams;
  physics::Robot robot;
  int n, m;
  std::unique_ptr<control::Controller> controller;  // none when driven from outside
  control::ColoredUniformNoise noise;
  RecordSchema schema;
  std::vector<double> internals, row;
  std::filesystem::path dir;
  RunResult result;
  std::unique_ptr<FileLock> lock;  // the run's lock (RunOptions::lock), held while the session lives
  std::unique_ptr<CsvSink> trace;

  double dt;
  long long interval, steps, first_row_step;
  long long k = 0;  // the next physics step
  long long rows = 0;
  std::vector<double> x, xn, y;
  Moments speed, omega_z;
  store::RunSummary s;
  store::FirstRolling first_rolling;
  long long airborne = 0, slipping = 0, contact_samples = 0, spinning = 0;
  double max_depth = 0.0;                               // [m]
  long long solver_sweeps = 0, solver_unconverged = 0;  // over the physics steps
  double slip_energy = 0.0;       // [W] the friction's power summed over the control steps after the first
  physics::Observation start, o;  // o: the observation of the pending control step
  double r = 0.0;                 // ... its reward
  double last_xy[2] = {0.0, 0.0};
  std::string started_utc;
  std::chrono::steady_clock::time_point t0;
  bool diverged = false, finished = false;
  long long checkpoint_steps = 0;  // control steps between checkpoints; 0: none

  Impl(const Scene& sc, const RunOptions& options, Driver d)
      : scene(sc),
        p(sc.params),
        driver(d),
        streams(p.seed),
        robot(p.robot, p.physics, streams.robot),
        n(robot.numSensors()),
        m(robot.numMotors()),
        controller(d == Driver::Scene ? makeController(p, n, m, streams.controller) : nullptr),
        noise(n, p.noise.strength, p.noise.tau, streams.noise),
        schema(RecordSchema::run(n, m, robot.definition().numSliders(),
                                 controller ? controller->internalColumns() : std::vector<ColumnGroup>{})),
        internals(controller ? controller->internalNames().size() : 0),
        row(schema.size()),
        dir(options.out_dir),
        dt(p.physics.dt),
        interval(p.physics.control_interval),
        steps(std::llround(p.duration / dt)),
        // The first control step whose time is at or after output.trace_from; rows keep the phase of step 0.
        first_row_step(
            static_cast<long long>(std::ceil(p.output.trace_from / (dt * static_cast<double>(interval)) - 1e-9))),
        x(n),
        xn(n),
        y(m, 0.0) {
    namespace fs = std::filesystem;
    // Everything that can be refused is checked before the first byte is written.
    control::validate(p.reward);
    std::error_code resume_ec;
    if (options.resume && !fs::is_regular_file(dir / kCheckpointFile, resume_ec)) {  // refused before anything is made
      throw UserError(fmt::format("the checkpoint {}: there is none to continue from",
                                  quoteValue((dir / kCheckpointFile).string())));
    }
    // A branch's snapshot and the rows before it, found and checked before anything is made.
    std::optional<Snapshot> branch;
    std::string branch_rows;
    if (!options.start_state.empty()) {
      if (options.resume)
        throw UserError("a run either continues from its checkpoint or starts from a state, not both");
      std::error_code same_ec;
      if (fs::equivalent(options.branch_from, options.out_dir, same_ec)) {
        throw UserError(
            fmt::format("the state to start from: the run directory {} is the one it was taken in; a "
                        "branch goes into a directory of its own (the parent's run would be replaced)",
                        quoteValue(options.out_dir)));
      }
      branch = read(options.start_state, "the state to start from");
      branch_rows = rowsOfSnapshot(options.branch_from, branch->trace);
    }
    ensureWritableDirectory(options.out_dir);
    if (options.lock) lock = lockRunDirectory(options.out_dir);
    checkpoint_steps =
        p.output.checkpoint_every > 0
            ? std::max(1LL, std::llround(p.output.checkpoint_every / (dt * static_cast<double>(interval))))
            : 0;
    const Formatting formatting = options.background_trace ? Formatting::Background : Formatting::Inline;
    t0 = std::chrono::steady_clock::now();
    if (options.resume) {
      resume(formatting);
      return;
    }
    // A run directory never mixes two runs: whatever an earlier run left goes first, and the caller says so.
    // (A killed gso render leaves video.mp4.tmp.)
    for (const std::string& stale :
         {std::string(store::RunRecord::kCompleteFile), std::string(store::RunRecord::kDivergedFile),
          std::string(store::kTraceFile), AtomicFile::temporaryPath(store::kTraceFile), std::string(kCheckpointFile),
          std::string("video.mp4"), render::partialVideoPath("video.mp4")}) {
      std::error_code ec;
      if (fs::symlink_status(dir / stale, ec).type() == fs::file_type::not_found) continue;
      removeOldFile((dir / stale).string());
      result.removed.push_back(stale);
    }
    removeCheckpointLeftovers(dir);
    if (branch) {
      const std::string rows_file = (dir / AtomicFile::temporaryPath(store::kTraceFile)).string();
      try {
        std::ofstream out(rows_file, std::ios::binary | std::ios::trunc);
        out.write(branch_rows.data(), static_cast<std::streamsize>(branch_rows.size()));
        out.close();
        if (!out) throw UserError(fmt::format("cannot write {}", quoteValue(rows_file)));
        continueFrom(std::move(*branch), formatting);
      } catch (...) {
        std::error_code ec;
        fs::remove(rows_file, ec);  // the copied rows go with a branch that does not start
        throw;
      }
      return;
    }
    trace = std::make_unique<CsvSink>((dir / store::kTraceFile).string(), schema, formatting);
    start = robot.observe();
    last_xy[0] = start.position[0];
    last_xy[1] = start.position[1];
    started_utc = utcNow();
    if (steps > 0) sense();
  }

  // What identifies the run a checkpoint belongs to: every parameter, and the program (another gso may step
  // otherwise).
  std::string identity() const {
    return scene.table.toJson().dump() + "\n" + store::Program::current().toJson().dump();
  }

  // The run's state at the pending control step (after its sense()), with the trace synced as far as it goes: what
  // a checkpoint holds and Session::snapshot() gives.
  // The loop's counters and the summary's sums a snapshot holds, in the order it holds them: the one list its writer
  // and its reader share.
  std::array<long long*, 10> countFields() {
    return {&k,        &rows,          &s.control_steps,   &s.physics_steps, &airborne, &slipping, &contact_samples,
            &spinning, &solver_sweeps, &solver_unconverged};
  }
  std::array<double*, 8> valueFields() {
    return {&s.distance, &max_depth,         &slip_energy,       &last_xy[0],
            &last_xy[1], &start.position[0], &start.position[1], &r};
  }

  std::string snapshotBytes() {
    const FileDigest written = trace->sync();
    StateWriter w;
    w.tag(kCheckpointFormat);
    w.text(identity());
    w.tag("trace");
    w.i64(static_cast<long long>(written.bytes));
    w.text(written.fnv1a64);
    w.tag("loop");
    for (const long long* v : countFields()) w.i64(*v);
    for (const double* v : valueFields()) w.f64(*v);
    w.f64(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());  // the wall time so far
    w.f64s(xn);
    speed.save(w);
    omega_z.save(w);
    first_rolling.save(w);
    w.text(started_utc);
    w.bytes(robot.state().toBytes());
    w.bytes(controller ? controller->state() : std::string());
    noise.save(w);
    // The hash of all the above: a byte changed on the disk would otherwise pass every tag and length, and the run
    // continue from a state it never had.
    const std::string hash = fnv1a64Of(w.data());
    w.tag("fnv1a64");
    w.text(hash);
    return w.data();
  }

  void writeCheckpoint() { writeFileAtomically((dir / kCheckpointFile).string(), snapshotBytes()); }

  // A snapshot read whole, and checked, before anything of the run is changed: restore() and resume() either take
  // all of it or none.
  struct Snapshot {
    FileDigest trace;
    std::array<long long, 10> counts{};  // as countFields() lists them
    std::array<double, 8> values{};      // as valueFields() lists them
    double wall_time = 0.0;
    std::vector<double> xn;
    Moments speed, omega_z;
    store::FirstRolling first_rolling;
    std::string started_utc;
    physics::RobotState robot;
    std::string controller;
    std::optional<control::ColoredUniformNoise> noise;
  };

  Snapshot read(std::string_view bytes, const std::string& what) const {
    // First the hash at its end (the tag, then 16 hex digits, each with its length): of everything before it.
    constexpr size_t kTrailer = 8 + 7 + 8 + 16;
    {
      StateReader tail(bytes.size() >= kTrailer ? bytes.substr(bytes.size() - kTrailer) : bytes, what);
      tail.tag("fnv1a64");
      if (tail.text() != fnv1a64Of(std::string(bytes.substr(0, bytes.size() - kTrailer)))) {
        tail.fail("damaged: its content has another hash than it records");
      }
    }
    StateReader rd(bytes, what);
    Snapshot n;
    rd.tag(kCheckpointFormat);
    if (rd.text() != identity()) {
      rd.fail("it is of another run (other parameters, or another gso): it cannot be continued");
    }
    rd.tag("trace");
    n.trace.bytes = static_cast<std::uint64_t>(rd.i64());
    n.trace.fnv1a64 = rd.text();
    rd.tag("loop");
    for (long long& v : n.counts) v = rd.i64();
    for (double& v : n.values) v = rd.f64();
    n.wall_time = rd.f64();
    n.xn = rd.f64s();
    if (n.xn.size() != xn.size()) rd.fail("another number of sensors");
    n.speed.load(rd);
    n.omega_z.load(rd);
    n.first_rolling.load(rd);
    n.started_utc = rd.text();
    n.robot = physics::RobotState::fromBytes(rd.bytes(), what + " (its robot)");
    n.controller = rd.bytes();
    if (!controller && !n.controller.empty()) rd.fail("a controller's state, for a run driven from outside");
    n.noise = noise;
    n.noise->load(rd);
    rd.tag("fnv1a64");
    rd.text();  // checked first, below
    rd.end();
    const long long steps_done = n.counts[0];
    // Taken between control steps (a multiple of the interval) or at the end of the run.
    if (steps_done < 0 || steps_done > steps || (steps_done % interval != 0 && steps_done != steps)) {
      rd.fail("a step the run does not have");
    }
    // The robot's state checked as restore() checks it; the controller's tried on a new controller of the scene's
    // (a damaged one is refused here, before anything of the run changes).
    robot.check(n.robot);
    if (controller) makeController(p, this->n, m, Rng(0))->restore(n.controller, what + " (its controller)");
    return n;
  }

  // Puts a snapshot read by read() into the run: nothing here can fail.
  void apply(Snapshot&& n) {
    const std::array<long long*, 10> counts = countFields();
    for (size_t i = 0; i < counts.size(); ++i) *counts[i] = n.counts[i];
    const std::array<double*, 8> values = valueFields();
    for (size_t i = 0; i < values.size(); ++i) *values[i] = n.values[i];
    xn = std::move(n.xn);
    speed = n.speed;
    omega_z = n.omega_z;
    first_rolling = n.first_rolling;
    started_utc = std::move(n.started_utc);
    robot.restore(n.robot);
    if (controller) controller->restore(n.controller, "the run's own controller state");
    noise = std::move(*n.noise);
    // The pending control step as it was: the observation and the sensors from the restored robot, the seen sensors
    // (their noise drawn) and the reward from the snapshot.
    o = robot.observe();
    robot.sensors(x.data());
  }

  // The rows a snapshot's trace had, from the run directory it was taken in: the first `rows.bytes` bytes of its
  // trace.csv.tmp (a run still open) or its trace.csv (a finished one), whichever has the snapshot's hash.
  static std::string rowsOfSnapshot(const std::string& parent, const FileDigest& rows) {
    namespace fs = std::filesystem;
    if (parent.empty()) throw UserError("a state to start from needs the directory of the run it was taken in");
    for (const std::string& name : {AtomicFile::temporaryPath(store::kTraceFile), std::string(store::kTraceFile)}) {
      std::ifstream in(fs::path(parent) / name, std::ios::binary);
      if (!in) continue;
      std::string bytes(rows.bytes, '\0');
      in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
      if (static_cast<std::uint64_t>(in.gcount()) == rows.bytes && fnv1a64Of(bytes) == rows.fnv1a64) return bytes;
    }
    throw UserError(fmt::format(
        "the state to start from: the run directory {} holds no trace with its rows (the run's trace.csv or "
        "trace.csv.tmp, {} bytes of FNV-1a {}): it is not where the state was taken, or its steps were since undone",
        quoteValue(parent), rows.bytes, rows.fnv1a64));
  }

  void resume(Formatting formatting) {
    const std::string file = (dir / kCheckpointFile).string();
    const std::string what = fmt::format("the checkpoint {}", quoteValue(file));
    std::string bytes;
    {
      std::ifstream in(file, std::ios::binary);
      if (!in) throw UserError(what + ": there is none to continue from");
      bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    continueFrom(read(bytes, what), formatting);
    removeCheckpointLeftovers(dir);
  }

  // The run from a snapshot on, its trace.csv.tmp holding the snapshot's rows (a checkpoint's run, or a branch's
  // copied rows).
  void continueFrom(Snapshot&& n, Formatting formatting) {
    trace = std::make_unique<CsvSink>((dir / store::kTraceFile).string(), schema, formatting, n.trace);
    // The wall time goes on from the snapshot's, so that the record's real-time factor is of the whole run.
    t0 = std::chrono::steady_clock::now() -
         std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(n.wall_time));
    apply(std::move(n));
  }

  // Back to a snapshot of this run: read and checked whole, then the trace back to its rows then (checked by their
  // hash, so a snapshot of another run, or of steps since undone, changes nothing), then the state.
  void restore(std::string_view bytes) {
    Snapshot n = read(bytes, "gso.Simulation.restore: the state");
    trace->rewind(n.trace);
    apply(std::move(n));
  }

  // The pending control step's observation, sensors (with the scene's noise) and reward.
  void sense() {
    o = robot.observe();
    robot.sensors(x.data());
    noise.apply(x.data(), xn.data());
    r = control::reward(p.reward, o.velocity.data(), o.omega.data());
  }

  // The pending control step with these motors (or the controller's), then the physics steps to the next one.
  void step(const double* motors) {
    if (controller) {
      controller->step(o.time, xn.data(), r, y.data());
    } else {
      // Recorded as the robot applies them: clipped to [-1, 1], as the controllers' are.
      for (int i = 0; i < m; ++i) {
        if (!std::isfinite(motors[i]))
          throw UserError(fmt::format("motor {} = {} is not a finite number", i, motors[i]));
        y[i] = std::clamp(motors[i], -1.0, 1.0);
      }
    }
    robot.setMotors(y.data());
    const double v_abs = norm3(o.velocity.data());
    speed.add(v_abs);
    omega_z.add(std::abs(o.omega[2]));
    if (std::abs(o.omega[2]) > store::kSpinningSpeed) ++spinning;
    if (k > 0) {  // the contact of the physics step before; at t = 0 there is none yet
      ++contact_samples;
      if (o.contact.points == 0) ++airborne;
      if (o.contact.points > 0 && o.contact.slip_speed > store::kSlipSpeed) ++slipping;
      slip_energy += o.contact.slip_power;
    }
    first_rolling.add(o.time, v_abs);
    s.distance += std::hypot(o.position[0] - last_xy[0], o.position[1] - last_xy[1]);
    last_xy[0] = o.position[0];
    last_xy[1] = o.position[1];
    if (s.control_steps >= first_row_step && s.control_steps % p.output.trace_every == 0) {
      if (!internals.empty()) controller->internals(internals.data());
      schema.flatten(StepRecord{o.time, x.data(), xn.data(), y.data(), r, internals.data(), &o}, row.data());
      trace->write(row.data());
      ++rows;
    }
    ++s.control_steps;
    try {
      do {
        robot.step();
        max_depth = std::max(max_depth, robot.contact().max_depth);
        solver_sweeps += robot.contact().solver_sweeps;
        if (!robot.contact().solver_converged) ++solver_unconverged;
        ++s.physics_steps;
        ++k;
      } while (k < steps && k % interval != 0);
    } catch (const SimulationError& e) {
      diverge(e);
      return;
    }
    // The next control step's observation, and after the last interval the state the run ends in (what a caller
    // stepping from outside sees last; nothing records it).
    sense();
    if (checkpoint_steps > 0 && k < steps && s.control_steps % checkpoint_steps == 0) writeCheckpoint();
  }

  // The run's record with its provenance and driver; the status and what follows it are the caller's.
  store::RunRecord newRecord() const {
    store::RunRecord record = store::runRecordOf(scene, started_utc);
    record.driver = driver == Driver::External ? "external" : "";
    return record;
  }

  void diverge(const SimulationError& e) {
    store::RunRecord record = newRecord();
    record.status = store::RunStatus::Diverged;
    record.error = e.what();
    record.time = e.time();
    record.quantity = e.quantity();
    writeFileAtomically((dir / store::RunRecord::kDivergedFile).string(), record.toJson().dump(2) + "\n");
    std::error_code ec;
    std::filesystem::remove(dir / kCheckpointFile, ec);  // a diverged run is not continued
    result.error = e.what();
    diverged = true;
    trace.reset();  // its temporary file goes
  }

  RunResult finish() {
    namespace fs = std::filesystem;
    finished = true;
    if (diverged) return result;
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
    s.spin_fraction = static_cast<double>(spinning) / static_cast<double>(std::max(s.control_steps, 1LL));
    s.max_contact_depth = max_depth;
    const double physics_steps = static_cast<double>(std::max(s.physics_steps, 1LL));
    s.mean_solver_sweeps = static_cast<double>(solver_sweeps) / physics_steps;
    s.solver_unconverged_fraction = static_cast<double>(solver_unconverged) / physics_steps;
    s.first_rolling_s = first_rolling.result(end.time);
    s.real_time_factor = wall_time > 0 ? s.simulated_time / wall_time : 0.0;

    trace->commit();
    // A trace under its final name stands only with its meta.json: if that cannot be written (a full disk,
    // out of memory), the trace goes too.
    try {
      store::RunRecord record = newRecord();
      record.status = store::RunStatus::Complete;
      record.wall_time_s = wall_time;
      record.summary = s;
      // What a complete run's trace must be, checked before a batch keeps the run (store::checkRun) ...
      const FileDigest digest = trace->digest();
      record.trace = {store::kTraceFile, rows, digest.bytes, digest.fnv1a64};
      // ... and of the summary, which a batch's summaries are made from: the hash of its compact JSON text.
      record.summary_fnv1a64 = fnv1a64Of(s.toJson().dump());
      writeFileAtomically((dir / store::RunRecord::kCompleteFile).string(), record.toJson().dump(2) + "\n");
      std::error_code ec;
      fs::remove(dir / kCheckpointFile, ec);  // the run is whole
    } catch (...) {
      std::error_code ec;
      fs::remove(dir / store::kTraceFile, ec);
      throw;
    }
    result.ok = true;
    result.summary = s;
    result.wall_time = wall_time;
    return result;
  }
};

Session::Session(const Scene& scene, const RunOptions& options, Driver driver)
    : impl_(std::make_unique<Impl>(scene, options, driver)) {}
Session::~Session() = default;

int Session::numSensors() const { return impl_->n; }
int Session::numMotors() const { return impl_->m; }
bool Session::done() const { return impl_->diverged || impl_->k >= impl_->steps; }
bool Session::diverged() const { return impl_->diverged; }
const std::string& Session::error() const { return impl_->result.error; }
double Session::time() const { return impl_->o.time; }
double Session::reward() const { return impl_->r; }
const std::vector<double>& Session::sensors() const { return impl_->x; }
const std::vector<double>& Session::seenSensors() const { return impl_->xn; }
const physics::Observation& Session::observation() const { return impl_->o; }
const physics::RobotDefinition& Session::robot() const { return impl_->robot.definition(); }

std::string Session::snapshot() {
  GSO_CHECK(!impl_->finished, "a snapshot of a finished session");
  if (impl_->diverged) throw UserError("the run diverged: it has no state to take");
  return impl_->snapshotBytes();
}

void Session::restore(std::string_view bytes) {
  GSO_CHECK(!impl_->finished, "a restore into a finished session");
  if (impl_->diverged) throw UserError("the run diverged: its trace is gone, nothing can be restored into it");
  impl_->restore(bytes);
}

void Session::step(const double* motors) {
  GSO_CHECK(!done() && !impl_->finished, "a step of a session that is done");
  GSO_CHECK(motors != nullptr || impl_->controller != nullptr, "an external session's step without motors");
  impl_->step(motors);
}

RunResult Session::finish() {
  GSO_CHECK(!impl_->finished, "a session finished twice");
  return impl_->finish();
}

RunResult runScene(const Scene& scene, const RunOptions& options) {
  Session session(scene, options, Driver::Scene);
  return runToEnd(session, scene, options);
}

RunResult runToEnd(Session& session, const Scene& scene, const RunOptions& options) {
  ProgressBar bar(options.progress && ProgressBar::stderrIsTerminal(), scene.params.duration / 60.0, "min");
  long long control_steps = 0;
  while (!session.done()) {
    session.step(nullptr);
    if ((++control_steps & 1023) == 0) bar.update(session.time() / 60.0);
  }
  bar.finish();
  return session.finish();
}

}  // namespace gso::run
