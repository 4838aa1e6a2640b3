#include "experiment/record.h"

#include <cmath>
#include <iterator>

#include <fmt/compile.h>

#include "physics/robot.h"

namespace gso::experiment {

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
  s.groups_.push_back(G::vector("slider", sliders, "", "m", "mass positions along their sliders"));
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
  *out++ = std::sqrt(o.velocity[0] * o.velocity[0] + o.velocity[1] * o.velocity[1] + o.velocity[2] * o.velocity[2]);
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

CsvSink::CsvSink(const std::string& path, const RecordSchema& schema) : file_(path), columns_(schema.size()) {
  auto out = std::back_inserter(buf_);
  bool first = true;
  for (const auto& name : schema.names()) {
    fmt::format_to(out, first ? "{}" : ",{}", name);
    first = false;
  }
  fmt::format_to(out, "\n");
}

void CsvSink::write(const double* row) {
  // Each value in its shortest round-trip form (fmt's "{}"), formatted straight into the buffer with the format
  // compiled: the run-time format parsing cost more than the physics step (bench/peers). 24 characters hold
  // any double ("-2.2250738585072014e-308").
  constexpr size_t kMaxChars = 25;
  const size_t start = buf_.size();
  buf_.resize(start + columns_ * kMaxChars + 1);
  char* p = buf_.data() + start;
  for (size_t k = 0; k < columns_; ++k) {
    if (k > 0) *p++ = ',';
    p = fmt::format_to(p, FMT_COMPILE("{}"), row[k]);
  }
  *p++ = '\n';
  buf_.resize(static_cast<size_t>(p - buf_.data()));
  if (buf_.size() > (1 << 20)) flush();
}

void CsvSink::flush() {
  file_.stream().write(buf_.data(), static_cast<std::streamsize>(buf_.size()));
  buf_.clear();
}

void CsvSink::commit() {
  flush();
  file_.commit();
}

}  // namespace gso::experiment
