// The per-step record: one definition of the columns of trace.csv (names, units, meanings), of how a step
// becomes a row, and of where rows go. `gso run` and `gso replay` write through it, the figure and video
// readers name their columns with it, and `gso columns` prints it (the README's column table is that output).
//
// A record is a flat row of doubles in schema order. A RecordSink stores rows; CsvSink is the trace.csv of
// today, and another format (compressed, columnar) is one more RecordSink.
#pragma once

#include <condition_variable>
#include <deque>
#include <exception>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include "core/atomic_file.h"
#include "core/columns.h"

namespace gso::physics {
struct Observation;
}  // namespace gso::physics

namespace gso::run {

// Column names that readers look up (figures, video, analysis).
namespace column {
inline constexpr const char* kTime = "t";
inline constexpr const char* kReward = "reward";
inline constexpr const char* kSpeed = "speed";
inline constexpr const char* kEnergy = "energy";
// The homeokinetic controller's internals that figures and videos read (Homeokinetic::internalColumns).
inline constexpr const char* kPhi = "phi";
inline constexpr const char* kPhiResidual = "phi_residual";
inline constexpr const char* kPosition[3] = {"pos_x", "pos_y", "pos_z"};
inline constexpr const char* kQuaternion[4] = {"quat_w", "quat_x", "quat_y", "quat_z"};
inline constexpr const char* kVelocity[3] = {"vel_x", "vel_y", "vel_z"};
inline constexpr const char* kOmega[3] = {"omega_x", "omega_y", "omega_z"};
std::string sensor(int i);      // x<i>: the sensors x
std::string seenSensor(int i);  // xn<i>: the sensors as the controller saw them
std::string motor(int i);       // y<i>
std::string slider(int i);      // slider<i>
}  // namespace column

// What one control step produced. Pointers reference the loop's buffers; `robot` is null in a replay.
struct StepRecord {
  double t = 0.0;
  const double* x = nullptr;   // sensors (run only)
  const double* xn = nullptr;  // sensors as the controller saw them
  const double* y = nullptr;   // motors
  double reward = 0.0;
  const double* internals = nullptr;  // the controller's internals, in its internalColumns() order
  const physics::Observation* robot = nullptr;
};

class RecordSchema {
 public:
  // The trace of `gso run`: t, x, xn, y, reward, controller internals, pose, velocities, speed, sliders, energy.
  static RecordSchema run(int sensors, int motors, int sliders, const std::vector<ColumnGroup>& internals);
  // The trace of `gso replay`: t, xn, y, reward, controller internals.
  static RecordSchema replay(int sensors, int motors, const std::vector<ColumnGroup>& internals);

  const std::vector<ColumnGroup>& groups() const { return groups_; }
  std::vector<std::string> names() const { return columnNames(groups_); }
  size_t size() const { return size_; }
  // Writes the row of `step` (size() values) to `out`.
  void flatten(const StepRecord& step, double* out) const;
  // The schema as a Markdown table: column(s), unit, meaning.
  std::string markdown() const;

 private:
  std::vector<ColumnGroup> groups_;
  size_t size_ = 0;
  int sensors_ = 0, motors_ = 0, sliders_ = 0, internals_ = 0;
  bool with_robot_ = false;
};

class RecordSink {
 public:
  virtual ~RecordSink() = default;
  virtual void write(const double* row) = 0;
  // Makes the record complete and visible; a sink destroyed without commit() leaves nothing behind.
  virtual void commit() = 0;
};

// trace.csv: a header row of column names, then one line per record, each number in the shortest form that
// reads back to the same double. Written under a temporary name and renamed by commit().
//
// Formatting the numbers costs about as much as a third of a physics step per value column (50 ns a value).
// With Formatting::Background a second thread formats and writes, the caller only copies the row: a single
// run then uses a second core for its trace. Batches, which keep every core busy with runs, format inline.
// The file is the same byte for byte either way; an error on the thread is rethrown by a later write()
// or by commit().
enum class Formatting { Inline, Background };

class CsvSink final : public RecordSink {
 public:
  CsvSink(const std::string& path, const RecordSchema& schema, Formatting formatting = Formatting::Inline);
  // Continues the trace a killed run left at a checkpoint: `path`.tmp's first `prefix` bytes (AtomicFile's check),
  // the header among them.
  CsvSink(const std::string& path, const RecordSchema& schema, Formatting formatting, const FileDigest& prefix);
  ~CsvSink() override;
  CsvSink(const CsvSink&) = delete;
  CsvSink& operator=(const CsvSink&) = delete;
  void write(const double* row) override;
  void commit() override;
  // The size and hash of the file, once committed (what meta.json records).
  FileDigest digest() const { return file_.digest(); }
  // Writes every row given so far to the temporary file and returns its size and hash (what a checkpoint records).
  FileDigest sync();
  // Back to the rows written when sync() returned `prefix` (AtomicFile::rewind); the rows after them go.
  void rewind(const FileDigest& prefix);

 private:
  void format(const double* rows, size_t count);
  void flush();
  void handOver();
  void formatInBackground();
  void formatQueue();
  void stopThread(bool discard);

  AtomicFile file_;
  size_t columns_;
  fmt::memory_buffer buf_;  // after construction, touched only by the thread that formats

  // Background formatting: rows are copied into chunks, which the thread formats in order.
  bool background_ = false;
  std::vector<double> chunk_;
  size_t chunk_rows_ = 0;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<std::vector<double>> queue_;
  std::vector<std::vector<double>> spare_;
  bool closing_ = false;
  std::exception_ptr error_;
  std::thread thread_;
};

}  // namespace gso::run
