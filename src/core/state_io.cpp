#include "core/state_io.h"

#include <cstring>

#include "core/error.h"

namespace gso {

void StateWriter::u64(std::uint64_t v) {
  for (int k = 0; k < 8; ++k) out_ += static_cast<char>((v >> (8 * k)) & 0xff);
}

void StateWriter::tag(std::string_view name) { text(name); }

void StateWriter::f64(double v) {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &v, sizeof bits);
  u64(bits);
}

void StateWriter::i64(long long v) { u64(static_cast<std::uint64_t>(v)); }

void StateWriter::f64s(const std::vector<double>& v) {
  u64(v.size());
  for (const double x : v) f64(x);
}

void StateWriter::text(std::string_view v) {
  u64(v.size());
  out_.append(v.data(), v.size());
}

void StateReader::fail(const std::string& why) const {
  throw UserError(what_ + ": " + why + " (at byte " + std::to_string(at_) + " of " + std::to_string(data_.size()) +
                  ")");
}

std::uint64_t StateReader::u64() {
  if (data_.size() - at_ < 8) fail("cut short");
  std::uint64_t v = 0;
  for (int k = 0; k < 8; ++k) v |= static_cast<std::uint64_t>(static_cast<unsigned char>(data_[at_ + k])) << (8 * k);
  at_ += 8;
  return v;
}

void StateReader::tag(std::string_view name) {
  const size_t before = at_;
  const std::uint64_t n = u64();
  if (n != name.size() || data_.size() - at_ < n || data_.substr(at_, n) != name) {
    at_ = before;
    fail("expected the field '" + std::string(name) + "': not a state of this kind or version");
  }
  at_ += n;
}

double StateReader::f64() {
  const std::uint64_t bits = u64();
  double v = 0;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}

long long StateReader::i64() { return static_cast<long long>(u64()); }

bool StateReader::boolean() {
  const long long v = i64();
  if (v != 0 && v != 1) fail("a flag that is neither 0 nor 1");
  return v == 1;
}

std::vector<double> StateReader::f64s() {
  const std::uint64_t n = u64();
  if (n > (data_.size() - at_) / 8) fail("a list longer than the state");
  std::vector<double> v(n);
  for (double& x : v) x = f64();
  return v;
}

std::string StateReader::text() {
  const std::uint64_t n = u64();
  if (n > data_.size() - at_) fail("a text longer than the state");
  std::string s(data_.substr(at_, n));
  at_ += n;
  return s;
}

void StateReader::end() const {
  if (at_ != data_.size()) fail(std::to_string(data_.size() - at_) + " bytes more than the state holds");
}

}  // namespace gso
