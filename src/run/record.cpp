#include "run/record.h"

#include <algorithm>
#include <cmath>
#include <iterator>

#include <fmt/compile.h>

#include "core/norm3.h"
#include "physics/robot.h"

namespace gso::run {

namespace column {
std::string sensor(int i) { return "x" + std::to_string(i); }
std::string seenSensor(int i) { return "xn" + std::to_string(i); }
std::string motor(int i) { return "y" + std::to_string(i); }
std::string slider(int i) { return "slider" + std::to_string(i); }
}  // namespace column

namespace {

using G = ColumnGroup;

void addController(std::vector<G>& g, int sensors, int motors, const std::vector<G>& internals) {
  g.push_back(G::vector("xn", sensors, "", "", "the sensors as the controller saw them, after sensor noise"));
  g.push_back(G::vector("y", motors, "", "", "motor values y in [-1, 1] (Eq. 1); slider targets y * range * diameter"));
  g.push_back(G::scalar(column::kReward, "", "the reward r (Sec. 5); 0 without guidance"));
  for (const auto& i : internals) {
    if (i.size() > 0) g.push_back(i);
  }
}

int sizeOf(const std::vector<G>& groups) {
  int n = 0;
  for (const auto& g : groups) n += g.size();
  return n;
}

}  // namespace

RecordSchema RecordSchema::run(int sensors, int motors, int sliders, const std::vector<ColumnGroup>& internals) {
  RecordSchema s;
  s.sensors_ = sensors;
  s.motors_ = motors;
  s.sliders_ = sliders;
  s.internals_ = sizeOf(internals);
  s.with_robot_ = true;
  s.groups_.push_back(G::scalar(column::kTime, "s", "simulated time of the control step"));
  s.groups_.push_back(G::vector("x", sensors, "", "", "sensors: world z-component of each sensed body axis"));
  addController(s.groups_, sensors, motors, internals);
  s.groups_.push_back(G::labelled("pos", {"x", "y", "z"}, "m", "shell centre, world frame"));
  s.groups_.push_back(
      G::labelled("quat", {"w", "x", "y", "z"}, "", "shell orientation as a unit quaternion, body to world"));
  s.groups_.push_back(G::labelled("vel", {"x", "y", "z"}, "m/s", "velocity of the shell centre, world frame"));
  s.groups_.push_back(G::labelled("omega", {"x", "y", "z"}, "rad/s", "angular velocity of the shell, world frame"));
  s.groups_.push_back(G::scalar(column::kSpeed, "m/s", "|v| of the shell centre"));
  s.groups_.push_back(G::vector("slider", sliders, "", "m",
                                "slider positions as the original counted them: shell centre minus mass along the "
                                "slider's body axis"));
  s.groups_.push_back(G::scalar(column::kEnergy, "J", "mechanical energy: kinetic, gravity and contact springs"));
  s.size_ = static_cast<size_t>(sizeOf(s.groups_));
  return s;
}

RecordSchema RecordSchema::replay(int sensors, int motors, const std::vector<ColumnGroup>& internals) {
  RecordSchema s;
  s.sensors_ = sensors;
  s.motors_ = motors;
  s.internals_ = sizeOf(internals);
  s.groups_.push_back(G::scalar(column::kTime, "s", "time of the sensor row (its t, or step x control interval)"));
  addController(s.groups_, sensors, motors, internals);
  s.size_ = static_cast<size_t>(sizeOf(s.groups_));
  return s;
}

void RecordSchema::flatten(const StepRecord& r, double* out) const {
  *out++ = r.t;
  if (with_robot_) {
    for (int i = 0; i < sensors_; ++i) *out++ = r.x[i];
  }
  for (int i = 0; i < sensors_; ++i) *out++ = r.xn[i];
  for (int i = 0; i < motors_; ++i) *out++ = r.y[i];
  *out++ = r.reward;
  for (int i = 0; i < internals_; ++i) *out++ = r.internals[i];
  if (!with_robot_) return;
  const physics::Observation& o = *r.robot;
  for (double c : o.position) *out++ = c;
  for (double c : o.quaternion) *out++ = c;
  for (double c : o.velocity) *out++ = c;
  for (double c : o.omega) *out++ = c;
  *out++ = norm3(o.velocity.data());
  for (int i = 0; i < sliders_; ++i) *out++ = o.sliders[i];
  *out++ = o.energy();
}

std::string RecordSchema::markdown() const {
  std::string md = "| column | unit | meaning |\n|---|---|---|\n";
  for (const auto& g : groups_) {
    if (g.size() == 0) continue;
    std::string meaning;
    for (char c : g.description) meaning += c == '|' ? std::string("\\|") : std::string(1, c);
    md += fmt::format("| `{}` | {} | {} |\n", g.pattern(), g.unit.empty() ? "—" : g.unit, meaning);
  }
  return md;
}

namespace {
constexpr size_t kChunkRows = 256;  // rows handed to the formatting thread at a time
constexpr size_t kMaxQueued = 8;    // chunks in flight before write() waits
constexpr size_t kFlushBytes = 1 << 20;
}  // namespace

CsvSink::CsvSink(const std::string& path, const RecordSchema& schema, Formatting formatting)
    : file_(path), columns_(schema.size()), background_(formatting == Formatting::Background) {
  auto out = std::back_inserter(buf_);
  bool first = true;
  for (const auto& name : schema.names()) {
    fmt::format_to(out, first ? "{}" : ",{}", name);
    first = false;
  }
  fmt::format_to(out, "\n");
  if (background_) {
    chunk_.resize(kChunkRows * columns_);
    thread_ = std::thread([this] { formatInBackground(); });
  }
}

// Without commit() the file is discarded, so the rows still queued are not formatted.
CsvSink::~CsvSink() { stopThread(/*discard=*/true); }

CsvSink::CsvSink(const std::string& path, const RecordSchema& schema, Formatting formatting, const FileDigest& prefix)
    : file_(path, prefix), columns_(schema.size()), background_(formatting == Formatting::Background) {
  if (background_) {
    chunk_.resize(kChunkRows * columns_);
    thread_ = std::thread([this] { formatInBackground(); });
  }
}

FileDigest CsvSink::sync() {
  if (background_) {
    if (chunk_rows_ > 0) handOver();
    stopThread(/*discard=*/false);  // formats everything queued
    if (error_) std::rethrow_exception(error_);
  }
  flush();
  if (background_) {
    closing_ = false;
    thread_ = std::thread([this] { formatInBackground(); });
  }
  return file_.digest();
}

void CsvSink::rewind(const FileDigest& prefix) {
  sync();
  file_.rewind(prefix);
}

void CsvSink::stopThread(bool discard) {
  if (!thread_.joinable()) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (discard) queue_.clear();
    closing_ = true;
  }
  changed_.notify_all();
  thread_.join();
}

void CsvSink::format(const double* rows, size_t count) {
  // Each value in its shortest round-trip form (fmt's "{}"), formatted straight into the buffer with the format
  // compiled (parsing the format at run time cost more than the physics step). 24 characters hold any double
  // ("-2.2250738585072014e-308").
  constexpr size_t kMaxChars = 25;
  for (size_t r = 0; r < count; ++r) {
    const double* row = rows + r * columns_;
    const size_t start = buf_.size();
    buf_.resize(start + columns_ * kMaxChars + 1);
    char* p = buf_.data() + start;
    for (size_t k = 0; k < columns_; ++k) {
      if (k > 0) *p++ = ',';
      p = fmt::format_to(p, FMT_COMPILE("{}"), row[k]);
    }
    *p++ = '\n';
    buf_.resize(static_cast<size_t>(p - buf_.data()));
    if (buf_.size() > kFlushBytes) flush();
  }
}

void CsvSink::write(const double* row) {
  if (!background_) {
    format(row, 1);
    return;
  }
  std::copy(row, row + columns_, chunk_.begin() + static_cast<std::ptrdiff_t>(chunk_rows_ * columns_));
  if (++chunk_rows_ == kChunkRows) handOver();
}

void CsvSink::handOver() {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [this] { return queue_.size() < kMaxQueued || error_; });
  if (error_) std::rethrow_exception(error_);
  chunk_.resize(chunk_rows_ * columns_);
  queue_.push_back(std::move(chunk_));
  if (spare_.empty()) {
    chunk_.clear();
  } else {
    chunk_ = std::move(spare_.back());
    spare_.pop_back();
  }
  chunk_.resize(kChunkRows * columns_);
  chunk_rows_ = 0;
  lock.unlock();
  changed_.notify_all();
}

void CsvSink::formatInBackground() {
  try {
    formatQueue();
  } catch (...) {  // out of memory outside format(): reported by commit(), never a terminate
    std::lock_guard<std::mutex> lock(mutex_);
    if (!error_) error_ = std::current_exception();
    queue_.clear();
    closing_ = true;
  }
  changed_.notify_all();
}

void CsvSink::formatQueue() {
  for (;;) {
    std::vector<double> chunk;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      changed_.wait(lock, [this] { return !queue_.empty() || closing_; });
      if (queue_.empty()) return;
      chunk = std::move(queue_.front());
      queue_.pop_front();
    }
    try {
      format(chunk.data(), chunk.size() / columns_);
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex_);
      error_ = std::current_exception();
      queue_.clear();
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      spare_.push_back(std::move(chunk));
    }
    changed_.notify_all();
  }
}

void CsvSink::flush() {
  file_.write(buf_.data(), buf_.size());
  buf_.clear();
}

void CsvSink::commit() {
  if (background_) {
    if (chunk_rows_ > 0) handOver();
    stopThread(/*discard=*/false);  // formats everything queued, then ends
    if (error_) std::rethrow_exception(error_);
  }
  flush();
  file_.commit();
}

}  // namespace gso::run
