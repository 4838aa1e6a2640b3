// The binary form of a state value (a robot's, a controller's, a run's): a sequence of tagged fields, each double
// written as its IEEE 754 bit pattern (little-endian, on any machine), so that a state read back is the state
// written to the last bit, and a run continued from it is the run never stopped. A reader checks every tag and
// length and refuses a state of another kind or version by name, never reading past its end.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace gso {

class StateWriter {
 public:
  void tag(std::string_view name);  // a field's name, checked on reading
  void f64(double v);
  void i64(long long v);
  void boolean(bool v) { i64(v ? 1 : 0); }
  void f64s(const std::vector<double>& v);
  void text(std::string_view v);
  void bytes(std::string_view v) { text(v); }  // a nested state
  const std::string& data() const { return out_; }

 private:
  void u64(std::uint64_t v);
  std::string out_;
};

class StateReader {
 public:
  // `what` names the state in messages ("the checkpoint 'run/state.bin'").
  StateReader(std::string_view data, std::string what) : data_(data), what_(std::move(what)) {}
  // Throws UserError naming `what` when the next field is not `name`.
  void tag(std::string_view name);
  double f64();
  long long i64();
  bool boolean();
  std::vector<double> f64s();
  std::string text();
  std::string bytes() { return text(); }
  // Throws UserError when anything is left.
  void end() const;
  size_t position() const { return at_; }  // bytes read so far
  [[noreturn]] void fail(const std::string& why) const;

 private:
  std::uint64_t u64();
  std::string_view data_;
  size_t at_ = 0;
  std::string what_;
};

}  // namespace gso
