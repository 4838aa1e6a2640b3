#include "scene/param_table.h"

#include <sys/stat.h>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <type_traits>
#include <utility>

#include "core/quote.h"

namespace gso {

namespace {

// Counts a stream's documents for loadDocuments, noting where each begins.
class DocumentStarts : public YAML::EventHandler {
 public:
  YAML::Mark start;  // of the first node of the document being read
  bool seen = false;
  void OnDocumentStart(const YAML::Mark&) override { seen = false; }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& m, YAML::anchor_t) override { note(m); }
  void OnAlias(const YAML::Mark& m, YAML::anchor_t) override { note(m); }
  void OnScalar(const YAML::Mark& m, const std::string&, YAML::anchor_t, const std::string&) override { note(m); }
  void OnSequenceStart(const YAML::Mark& m, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    note(m);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& m, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    note(m);
  }
  void OnMapEnd() override {}

 private:
  void note(const YAML::Mark& m) {
    if (!seen) start = m;
    seen = true;
  }
};

// The YAML documents of `text`, as YAML::LoadAll gives them, without its endless loop: yaml-cpp 0.7 (Debian 12's)
// returns a document it cannot begin (a ',' at the top level) as a null document without consuming the token, and
// LoadAll asks for the next one for ever, allocating as it goes (jbeder/yaml-cpp#1040; fixed in 0.8 by #1319). A
// first pass of a parser of its own refuses a document that begins where the one before it began, as YAML's syntax
// error; after it LoadAll ends. Throws YAML::Exception, as LoadAll does.
std::vector<YAML::Node> loadDocuments(const std::string& text) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  DocumentStarts starts;
  std::optional<YAML::Mark> previous;
  while (parser.HandleNextDocument(starts)) {
    if (starts.seen && previous && starts.start.pos <= previous->pos) {
      throw YAML::ParserException(starts.start, "a ',' or another token that begins no node");
    }
    if (starts.seen) previous = starts.start;
  }
  return YAML::LoadAll(text);
}

}  // namespace

namespace {

constexpr const char* kDurationExpectation = "a duration (seconds, or a number with unit ms, s, m or min, h)";

// "file:7: " when the line is known (1-based), "file: " otherwise (--set, or nodes without a mark).
std::string where(const std::string& source, int line) {
  return line > 0 ? fmt::format("{}:{}: ", source, line) : fmt::format("{}: ", source);
}

std::string trim(const std::string& s) {
  const auto not_space = [](unsigned char c) { return !std::isspace(c); };
  auto b = std::find_if(s.begin(), s.end(), not_space);
  auto e = std::find_if(s.rbegin(), s.rend(), not_space).base();
  return b < e ? std::string(b, e) : std::string();
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

// Columns are aligned by code points, not bytes, so units such as "°" or "µm" do not skew the table.
size_t displayWidth(const std::string& s) {
  return static_cast<size_t>(
      std::count_if(s.begin(), s.end(), [](char c) { return (static_cast<unsigned char>(c) & 0xC0) != 0x80; }));
}

size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string lastComponent(const std::string& path) {
  const auto dot = path.rfind('.');
  return dot == std::string::npos ? path : path.substr(dot + 1);
}

enum class RealParse { Ok, NotNumber, NotFinite, Underflow };

// Strict: the whole text must be a decimal number. YAML allows a leading '+', which from_chars does not.
// The YAML spellings of infinity and NaN are recognised so the message can say "finite" rather than "number".
RealParse parseReal(const std::string& text, double* out) {
  std::string s = text;
  if (s.size() > 1 && s[0] == '+' && s[1] != '-' && s[1] != '+') s.erase(0, 1);
  std::string body = lower(s.size() > 1 && s[0] == '-' ? s.substr(1) : s);
  if (body == ".inf" || body == ".nan" || body == "inf" || body == "nan" || body == "infinity") {
    return RealParse::NotFinite;
  }
  double v = 0;
  const char* end = s.data() + s.size();
  const auto [ptr, ec] = std::from_chars(s.data(), end, v);
  if (ec == std::errc::invalid_argument || ptr != end) return RealParse::NotNumber;
  // Out of range is either too large (overflow) or too close to zero for a double (1e-400: underflow).
  if (ec == std::errc::result_out_of_range) {
    return std::abs(std::strtod(s.c_str(), nullptr)) < 1.0 ? RealParse::Underflow : RealParse::NotFinite;
  }
  if (!std::isfinite(v)) return RealParse::NotFinite;
  *out = v;
  return RealParse::Ok;
}

std::string unitSuffix(const std::string& unit) { return unit.empty() ? "" : fmt::format(" [{}]", unit); }

std::string rangeText(double lo, double hi, const std::string& unit) {
  return fmt::format("[{}, {}]{}", lo, hi, unit.empty() ? "" : " " + unit);
}

// How a node the user gave is quoted back in a message.
std::string nodeText(const YAML::Node& n) {
  if (n.IsNull()) return "an empty value";
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a map";
  return quoteValue(n.Scalar());
}

nlohmann::json boundJson(double b) { return std::isfinite(b) ? nlohmann::json(b) : nlohmann::json(nullptr); }

[[noreturn]] void registrationError(const std::string& path, const std::string& what) {
  throw std::logic_error(fmt::format("ParamTable: key '{}': {}", path, what));
}

void checkRealRange(const std::string& path, double def, double lo, double hi) {
  if (std::isnan(lo) || std::isnan(hi) || lo > hi) {
    registrationError(path, fmt::format("bad range [{}, {}]", lo, hi));
  }
  if (!std::isfinite(def) || def < lo || def > hi) {
    registrationError(path, fmt::format("default {} outside range [{}, {}]", def, lo, hi));
  }
}

}  // namespace

// Walks one YAML document (or one --set value) against the table and stages the converted values, so that
// nothing is written to the targets until the whole input has been validated.
class ParamTable::Loader {
 public:
  Loader(const ParamTable& table, std::string source, bool with_lines)
      : t_(table), source_(std::move(source)), with_lines_(with_lines) {}

  // `path` is the dotted key of `n` ("" for the document root); `key_line` is where its key was written.
  void walk(const std::string& path, const YAML::Node& n, int key_line) {
    const auto it = t_.index_.find(path);
    if (it != t_.index_.end()) {
      const auto [first, inserted] = assigned_.emplace(path, key_line);
      if (!inserted) fail(key_line, duplicateKey(path, first->second));
      key_line_ = key_line;
      staged_.emplace_back(it->second, leaf(t_.params_[it->second], n));
      staged_lines_.push_back(with_lines_ ? key_line : 0);
      return;
    }
    if (!path.empty() && t_.sections_.count(path) == 0) fail(key_line, unknownKey(path));
    // An empty section ("physics:" with nothing under it) is harmless, so it is accepted.
    if (n.IsNull()) return;
    if (!n.IsMap()) {
      if (path.empty()) fail(lineOf(n), fmt::format("a scene must be a map of keys, got {}", nodeText(n)));
      fail(lineOf(n), fmt::format("key '{}' is a section and expects a map of keys, got {}", path, nodeText(n)));
    }
    // yaml-cpp keeps both entries of a repeated key, and lookups would silently pick one of them.
    std::map<std::string, int> seen;
    for (auto kv = n.begin(); kv != n.end(); ++kv) {
      // Copies, not references: the iterator's operator-> yields a temporary pair.
      const YAML::Node key = kv->first;
      const YAML::Node value = kv->second;
      const int line = lineOf(key);
      if (!key.IsScalar()) {
        fail(line, fmt::format("keys must be plain names, got {}{}", nodeText(key),
                               path.empty() ? "" : fmt::format(" in section '{}'", path)));
      }
      const std::string child = path.empty() ? key.Scalar() : path + "." + key.Scalar();
      const auto [first, inserted] = seen.emplace(key.Scalar(), line);
      if (!inserted) fail(line, duplicateKey(child, first->second));
      walk(child, value, line);
    }
  }

  void commit() const {
    if (t_.origins_.size() < t_.params_.size()) t_.origins_.resize(t_.params_.size());
    for (size_t i = 0; i < staged_.size(); ++i) {
      const auto& [index, value] = staged_[i];
      t_.store(t_.params_[index], value);
      t_.origins_[index] = staged_lines_[i] > 0 ? fmt::format("{}:{}", source_, staged_lines_[i]) : source_;
    }
  }

  std::string unknownKey(const std::string& path) const {
    // Candidates include sections, so a misspelt section name ("phyics") gets a suggestion too.
    std::vector<const std::string*> candidates;
    for (const auto& p : t_.params_) candidates.push_back(&p.path);
    for (const auto& s : t_.sections_) candidates.push_back(&s);
    const std::string* best = nullptr;
    size_t best_distance = 0;
    for (const std::string* c : candidates) {
      const size_t d = editDistance(path, *c);
      if (d > 2 && lastComponent(path) != lastComponent(*c)) continue;
      if (best == nullptr || d < best_distance) {
        best = c;
        best_distance = d;
      }
    }
    std::string msg = fmt::format("unknown key {}", quoteValue(path));
    if (best != nullptr) msg += fmt::format(" (did you mean '{}'?)", *best);
    return msg;
  }

  [[noreturn]] void fail(int line, const std::string& what) const { throw ParamError(where(source_, line) + what); }

 private:
  // yaml-cpp marks an empty value ("dt:") at the following token, often the next line, so an empty value is
  // reported on the line of its key instead.
  int lineOf(const YAML::Node& n) const {
    if (!with_lines_) return 0;
    return n.IsNull() && key_line_ > 0 ? key_line_ : n.Mark().line + 1;
  }

  std::string duplicateKey(const std::string& path, int first_line) const {
    if (first_line > 0) return fmt::format("duplicate key '{}' (first given on line {})", path, first_line);
    return fmt::format("duplicate key '{}'", path);
  }

  [[noreturn]] void typeError(const YAML::Node& n, const std::string& who, const std::string& expected) const {
    fail(lineOf(n), fmt::format("{} expects {}, got {}", who, expected, nodeText(n)));
  }

  // `who` is "key 'a.b'" or "key 'a.b' entry 3", so list entries share the scalar messages.
  double real(const Param& p, const YAML::Node& n, const std::string& who) const {
    const std::string expected = "a real number" + unitSuffix(p.unit);
    if (!n.IsScalar()) typeError(n, who, expected);
    double v = 0;
    switch (parseReal(n.Scalar(), &v)) {
      case RealParse::NotNumber:
        typeError(n, who, expected);
      case RealParse::NotFinite:
        typeError(n, who, "a finite real number" + unitSuffix(p.unit));
      case RealParse::Underflow:
        fail(lineOf(n), fmt::format("{} = {} is too close to zero for a double (it would read as 0; the smallest is "
                                    "about 4.9e-324): write 0 if zero is meant",
                                    who, quoteValue(n.Scalar())));
      case RealParse::Ok:
        break;
    }
    if (v < p.lo || v > p.hi) {
      fail(lineOf(n), fmt::format("{} = {} is out of range {}", who, v, rangeText(p.lo, p.hi, p.unit)));
    }
    return v;
  }

  long long integer(const Param& p, const YAML::Node& n, const std::string& who) const {
    const std::string expected = "an integer" + unitSuffix(p.unit);
    if (!n.IsScalar()) typeError(n, who, expected);
    std::string s = n.Scalar();
    if (s.size() > 1 && s[0] == '+' && s[1] != '-' && s[1] != '+') s.erase(0, 1);
    long long v = 0;
    const char* end = s.data() + s.size();
    const auto [ptr, ec] = std::from_chars(s.data(), end, v);
    if (ec == std::errc::invalid_argument || ptr != end) typeError(n, who, expected);
    const std::string range = fmt::format("[{}, {}]{}", p.ilo, p.ihi, p.unit.empty() ? "" : " " + p.unit);
    // Too large for long long: quote the text, since there is no value to print.
    if (ec == std::errc::result_out_of_range) {
      fail(lineOf(n), fmt::format("{} = {} is out of range {}", who, quoteValue(n.Scalar()), range));
    }
    if (v < p.ilo || v > p.ihi) fail(lineOf(n), fmt::format("{} = {} is out of range {}", who, v, range));
    return v;
  }

  double duration(const Param& p, const YAML::Node& n, const std::string& who) const {
    if (!n.IsScalar()) typeError(n, who, kDurationExpectation);
    std::string s = trim(n.Scalar());
    if (s.size() > 1 && s[0] == '+' && s[1] != '-' && s[1] != '+') s.erase(0, 1);
    double number = 0;
    const char* end = s.data() + s.size();
    const auto [ptr, ec] = std::from_chars(s.data(), end, number);
    if (ec == std::errc::invalid_argument) typeError(n, who, kDurationExpectation);
    const std::string unit = trim(std::string(ptr, end));
    double factor = 0;
    if (unit.empty() || unit == "s") {
      factor = 1;
    } else if (unit == "ms") {
      factor = 1e-3;
    } else if (unit == "m" || unit == "min") {
      factor = 60;
    } else if (unit == "h") {
      factor = 3600;
    } else {
      typeError(n, who, kDurationExpectation);
    }
    const double v = number * factor;
    if (ec == std::errc::result_out_of_range || !std::isfinite(v)) typeError(n, who, "a finite duration");
    if (v < p.lo || v > p.hi) {
      const std::string given =
          unit.empty() ? fmt::format("{}", v) : fmt::format("{} ({} s)", quoteValue(n.Scalar()), v);
      fail(lineOf(n), fmt::format("{} = {} is out of range {}", who, given, rangeText(p.lo, p.hi, "s")));
    }
    return v;
  }

  Value leaf(const Param& p, const YAML::Node& n) const {
    const std::string who = fmt::format("key '{}'", p.path);
    switch (p.kind) {
      case Kind::Real:
        return real(p, n, who);
      case Kind::Int:
        return integer(p, n, who);
      case Kind::Duration:
        return duration(p, n, who);
      case Kind::Bool:
        if (n.IsScalar() && n.Scalar() == "true") return true;
        if (n.IsScalar() && n.Scalar() == "false") return false;
        typeError(n, who, "true or false");
      case Kind::Choice: {
        const std::string choices = fmt::format("{}", fmt::join(p.choices, ", "));
        if (!n.IsScalar()) typeError(n, who, "one of: " + choices);
        if (std::find(p.choices.begin(), p.choices.end(), n.Scalar()) == p.choices.end()) {
          fail(lineOf(n), fmt::format("{} = {} is not one of: {}", who, quoteValue(n.Scalar()), choices));
        }
        return n.Scalar();
      }
      case Kind::String:
        if (!n.IsScalar()) typeError(n, who, "a string");
        return n.Scalar();
      case Kind::RealList: {
        if (!n.IsSequence()) typeError(n, who, "a list of real numbers" + unitSuffix(p.unit));
        if (n.size() < p.min_len || n.size() > p.max_len) {
          std::string expected;
          if (p.min_len == p.max_len) {
            expected = fmt::format("exactly {}", p.min_len);
          } else if (p.max_len == kUnboundedLength) {
            expected = fmt::format("at least {}", p.min_len);
          } else {
            expected = fmt::format("{} to {}", p.min_len, p.max_len);
          }
          fail(lineOf(n),
               fmt::format("{} has {} {}, expects {}", who, n.size(), n.size() == 1 ? "entry" : "entries", expected));
        }
        std::vector<double> values;
        for (size_t i = 0; i < n.size(); ++i) {
          values.push_back(real(p, n[i], fmt::format("{} entry {}", who, i + 1)));
        }
        return values;
      }
    }
    fail(lineOf(n), "internal error: unhandled parameter kind");
  }

  const ParamTable& t_;
  std::string source_;
  bool with_lines_;
  int key_line_ = 0;                              // line of the key whose value is being converted
  std::map<std::string, int> assigned_;           // full leaf path -> line of its key
  std::vector<std::pair<size_t, Value>> staged_;  // param index -> validated value
  std::vector<int> staged_lines_;                 // the line of each staged key (0: none)
};

// ---- registration
// ------------------------------------------------------------------------------------------

void ParamTable::add(Param p) {
  const std::string& path = p.path;
  if (path.empty() || path.front() == '.' || path.back() == '.' || path.find("..") != std::string::npos) {
    registrationError(path, "empty path component");
  }
  // Restricting the characters keeps keys valid as YAML plain scalars and JSON pointers.
  for (char c : path) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-' && c != '.') {
      registrationError(path, fmt::format("invalid character '{}'", c));
    }
  }
  if (index_.count(path) != 0) registrationError(path, "registered twice");
  if (sections_.count(path) != 0) registrationError(path, "already a section of other keys");
  for (size_t dot = path.find('.'); dot != std::string::npos; dot = path.find('.', dot + 1)) {
    if (index_.count(path.substr(0, dot)) != 0) {
      registrationError(path, fmt::format("'{}' is already a key, so it cannot be a section", path.substr(0, dot)));
    }
  }
  for (size_t dot = path.find('.'); dot != std::string::npos; dot = path.find('.', dot + 1)) {
    sections_.insert(path.substr(0, dot));
  }
  index_.emplace(path, params_.size());
  params_.push_back(std::move(p));
}

namespace {

template <typename T>
T* requireTarget(const std::string& path, T* target) {
  if (target == nullptr) registrationError(path, "null target");
  return target;
}

}  // namespace

void ParamTable::addReal(const std::string& path, double* target, double lo, double hi, const std::string& unit,
                         const std::string& description) {
  checkRealRange(path, *requireTarget(path, target), lo, hi);
  Param p;
  p.path = path;
  p.kind = Kind::Real;
  p.target = target;
  p.def = *target;
  p.lo = lo;
  p.hi = hi;
  p.unit = unit;
  p.description = description;
  add(std::move(p));
}

namespace {

template <typename Int>
void checkIntRange(const std::string& path, Int def, Int lo, Int hi) {
  if (lo > hi || def < lo || def > hi) {
    registrationError(path, fmt::format("default {} outside range [{}, {}]", def, lo, hi));
  }
}

}  // namespace

void ParamTable::addInt(const std::string& path, long long* target, long long lo, long long hi, const std::string& unit,
                        const std::string& description) {
  checkIntRange(path, *requireTarget(path, target), lo, hi);
  addIntParam(path, target, *target, lo, hi, unit, description);
}

void ParamTable::addInt(const std::string& path, int* target, int lo, int hi, const std::string& unit,
                        const std::string& description) {
  checkIntRange(path, *requireTarget(path, target), lo, hi);
  addIntParam(path, target, *target, lo, hi, unit, description);
}

void ParamTable::addIntParam(const std::string& path, Target target, long long def, long long lo, long long hi,
                             const std::string& unit, const std::string& description) {
  Param p;
  p.path = path;
  p.kind = Kind::Int;
  p.target = std::move(target);
  p.def = def;
  p.ilo = lo;
  p.ihi = hi;
  p.unit = unit;
  p.description = description;
  add(std::move(p));
}

void ParamTable::addBool(const std::string& path, bool* target, const std::string& description) {
  Param p;
  p.path = path;
  p.kind = Kind::Bool;
  p.target = target;
  p.def = *requireTarget(path, target);
  p.description = description;
  add(std::move(p));
}

void ParamTable::addEnumChoice(const std::string& path, ChoiceTarget target, std::vector<std::string> names,
                               const std::string& description) {
  if (names.empty()) registrationError(path, "no choices");
  const std::string def = target.get();
  Param p;
  p.path = path;
  p.kind = Kind::Choice;
  p.target = std::move(target);
  p.def = def;
  p.choices = std::move(names);
  p.description = description;
  add(std::move(p));
}

void ParamTable::addChoice(const std::string& path, std::string* target, const std::vector<std::string>& choices,
                           const std::string& description) {
  if (choices.empty()) registrationError(path, "no choices");
  const std::string def = *requireTarget(path, target);
  if (std::find(choices.begin(), choices.end(), def) == choices.end()) {
    registrationError(path, fmt::format("default '{}' is not one of the choices", def));
  }
  Param p;
  p.path = path;
  p.kind = Kind::Choice;
  p.target = target;
  p.def = def;
  p.choices = choices;
  p.description = description;
  add(std::move(p));
}

void ParamTable::addString(const std::string& path, std::string* target, const std::string& description) {
  Param p;
  p.path = path;
  p.kind = Kind::String;
  p.target = target;
  p.def = *requireTarget(path, target);
  p.description = description;
  add(std::move(p));
}

void ParamTable::addRealList(const std::string& path, std::vector<double>* target, double lo, double hi, size_t min_len,
                             size_t max_len, const std::string& unit, const std::string& description) {
  const std::vector<double>& def = *requireTarget(path, target);
  if (min_len > max_len || def.size() < min_len || def.size() > max_len) {
    registrationError(path, fmt::format("default has {} entries, outside length {}..{}", def.size(), min_len, max_len));
  }
  for (double d : def) checkRealRange(path, d, lo, hi);
  if (def.empty()) checkRealRange(path, lo, lo, hi);
  Param p;
  p.path = path;
  p.kind = Kind::RealList;
  p.target = target;
  p.def = def;
  p.lo = lo;
  p.hi = hi;
  p.min_len = min_len;
  p.max_len = max_len;
  p.unit = unit;
  p.description = description;
  add(std::move(p));
}

void ParamTable::addRealList(const std::string& path, std::array<double, 3>* target, double lo, double hi,
                             const std::string& unit, const std::string& description) {
  const std::array<double, 3>& a = *requireTarget(path, target);
  for (double d : a) checkRealRange(path, d, lo, hi);
  Param p;
  p.path = path;
  p.kind = Kind::RealList;
  p.target = target;
  p.def = std::vector<double>(a.begin(), a.end());
  p.lo = lo;
  p.hi = hi;
  p.min_len = 3;
  p.max_len = 3;
  p.unit = unit;
  p.description = description;
  add(std::move(p));
}

void ParamTable::addDuration(const std::string& path, double* target, double lo, double hi,
                             const std::string& description) {
  checkRealRange(path, *requireTarget(path, target), lo, hi);
  Param p;
  p.path = path;
  p.kind = Kind::Duration;
  p.target = target;
  p.def = *target;
  p.lo = lo;
  p.hi = hi;
  p.unit = "s";
  p.description = description;
  add(std::move(p));
}

namespace {

template <typename... F>
struct Overloaded : F... {
  using F::operator()...;
};
template <typename... F>
Overloaded(F...) -> Overloaded<F...>;

}  // namespace

ParamTable::Value ParamTable::current(const Param& p) const {
  return std::visit(
      Overloaded{[](const ChoiceTarget& c) -> Value { return c.get(); },
                 [](int* t) -> Value { return static_cast<long long>(*t); },
                 [](std::array<double, 3>* t) -> Value { return std::vector<double>(t->begin(), t->end()); },
                 [](auto* t) -> Value { return *t; }},
      p.target);
}

void ParamTable::store(const Param& p, const Value& v) const {
  std::visit(Overloaded{[&v](const ChoiceTarget& c) { c.set(std::get<std::string>(v)); },
                        [&v](int* t) { *t = static_cast<int>(std::get<long long>(v)); },
                        [&v](std::array<double, 3>* t) {
                          const auto& list = std::get<std::vector<double>>(v);
                          std::copy(list.begin(), list.end(), t->begin());
                        },
                        [&v](auto* t) {
                          using T = std::remove_pointer_t<decltype(t)>;
                          *t = std::get<T>(v);
                        }},
             p.target);
}

// ---- loading
// -----------------------------------------------------------------------------------------------

std::string ParamTable::readYamlFile(const std::string& file) {
  // Only a regular file of a sane size is read: a FIFO would block, a device never end, and a huge file take
  // minutes and gigabytes in the YAML parser before it is refused.
  constexpr long long kMaxSceneBytes = 1 << 20;
  struct stat st {};
  if (file.empty()) throw ParamError("the scene file's path is empty");
  if (::stat(file.c_str(), &st) != 0) {
    throw ParamError(fmt::format("cannot read scene file '{}': {}", file, std::strerror(errno)));
  }
  if (!S_ISREG(st.st_mode)) {
    throw ParamError(fmt::format("scene file '{}' is not a regular file ({})", file,
                                 S_ISDIR(st.st_mode)    ? "a directory"
                                 : S_ISFIFO(st.st_mode) ? "a FIFO"
                                 : S_ISCHR(st.st_mode)  ? "a character device"
                                                        : "not a plain file"));
  }
  if (st.st_size > kMaxSceneBytes) {
    throw ParamError(fmt::format("scene file '{}' is {} bytes; scene files are at most {} bytes", file,
                                 static_cast<long long>(st.st_size), kMaxSceneBytes));
  }
  // POSIX stdio rather than ifstream so the message can carry strerror, and so a directory fails on read.
  std::FILE* f = std::fopen(file.c_str(), "rb");
  if (f == nullptr) {
    throw ParamError(fmt::format("cannot read scene file '{}': {}", file, std::strerror(errno)));
  }
  std::string text;
  char buf[8192];
  size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) text.append(buf, n);
  const bool failed = std::ferror(f) != 0;
  const int err = errno;
  std::fclose(f);
  if (failed) throw ParamError(fmt::format("cannot read scene file '{}': {}", file, std::strerror(err)));
  // yaml-cpp would take a leading NUL for UTF-16 and read the file as empty: YAML text holds no NUL.
  const size_t nul = text.find('\0');
  if (nul != std::string::npos) {
    throw ParamError(fmt::format("{}: byte {} is a NUL: not a YAML text file", file, nul + 1));
  }
  return text;
}

void ParamTable::loadYamlFile(const std::string& file) { loadYamlString(readYamlFile(file), file); }

void ParamTable::loadYamlString(const std::string& text, const std::string& source_name) {
  // YAML 1.2 (5.4) takes CR LF, CR and LF alike as a line break and reads each as LF; yaml-cpp knows only LF
  // and CR LF, and would read a file with CR line ends (classic Mac OS) as one comment or one scalar: the
  // defaults would run under the file's name. So every break becomes the LF it stands for, and line numbers
  // count CRs as lines, as an editor does.
  std::string normalised;
  normalised.reserve(text.size());
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '\r') {
      normalised += text[i];
    } else if (i + 1 >= text.size() || text[i + 1] != '\n') {
      normalised += '\n';
    }
  }
  std::vector<YAML::Node> docs;
  try {
    docs = loadDocuments(normalised);
  } catch (const YAML::Exception& e) {
    // yaml-cpp says only "bad file" when it gives up on nesting (it caps recursion): say what it means.
    const std::string msg =
        e.msg == "bad file" ? "the YAML nests too deeply to be a scene (yaml-cpp: bad file)" : e.msg;
    throw ParamError(where(source_name, e.mark.line + 1) + "YAML syntax error: " + msg);
  }
  if (docs.empty()) return;
  if (docs.size() > 1) {
    throw ParamError(where(source_name, docs[1].Mark().line + 1) +
                     fmt::format("contains {} YAML documents, expects one", docs.size()));
  }
  Loader loader(*this, source_name, true);
  loader.walk("", docs[0], 0);
  loader.commit();
}

void ParamTable::applyOverride(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos) {
    throw ParamError(fmt::format("--set: expected key=value, got {}", quoteValue(assignment)));
  }
  const std::string key = trim(assignment.substr(0, eq));
  if (key.empty()) throw ParamError(fmt::format("--set: missing key before '=' in {}", quoteValue(assignment)));
  applyValue(key, assignment.substr(eq + 1), "--set");
}

void ParamTable::applyValue(const std::string& path, const std::string& value_text, const std::string& source_name) {
  Loader loader(*this, source_name, false);
  if (path.empty()) loader.fail(0, fmt::format("missing key for value {}", quoteValue(value_text)));
  const auto it = index_.find(path);
  if (it == index_.end() && sections_.count(path) == 0) loader.fail(0, loader.unknownKey(path));

  YAML::Node node;
  std::string parse_error;
  try {
    const std::vector<YAML::Node> docs = loadDocuments(value_text);
    if (docs.size() > 1) {
      loader.fail(0, fmt::format("key '{}': value {} holds {} YAML documents, expects one", path,
                                 quoteValue(value_text), docs.size()));
    }
    if (!docs.empty()) node = docs[0];
  } catch (const YAML::Exception& e) {
    parse_error = e.msg;
  }
  const bool is_string = it != index_.end() && params_[it->second].kind == Kind::String;
  if (is_string && (!parse_error.empty() || !node.IsScalar())) {
    node = YAML::Node(value_text);
  } else if (!parse_error.empty()) {
    loader.fail(0, fmt::format("key '{}': cannot parse value '{}': {}", path, value_text, parse_error));
  }
  loader.walk(path, node, 0);
  loader.commit();
}

namespace {

// Whether applyValue reads `text` as the one scalar `text`, so that it needs no quotes.
bool readsAsItself(const std::string& text) {
  try {
    const std::vector<YAML::Node> docs = loadDocuments(text);
    return docs.size() == 1 && docs[0].IsScalar() && docs[0].Scalar() == text;
  } catch (const YAML::Exception&) {
    return false;
  }
}

void requireScalarOrList(const nlohmann::json& v, bool in_list) {
  const bool ok = v.is_boolean() || v.is_number_integer() || v.is_string() ||
                  (v.is_number_float() && std::isfinite(v.get<double>())) || (v.is_array() && !in_list);
  if (!ok) throw std::invalid_argument("ParamTable::valueText: not a boolean, finite number, string or list of them");
  if (v.is_array()) {
    for (const nlohmann::json& e : v) requireScalarOrList(e, true);
  }
}

}  // namespace

std::string ParamTable::valueText(const std::string& path, const nlohmann::json& value,
                                  const std::string& source_name) const {
  requireScalarOrList(value, false);
  if (value.is_string() && readsAsItself(value.get_ref<const std::string&>())) return value.get<std::string>();
  std::string text;
  try {
    text = value.dump();
  } catch (const nlohmann::json::type_error&) {
    Loader(*this, source_name, false).fail(0, fmt::format("key '{}' is not valid UTF-8 text", path));
  }
  // applyValue takes any text that is no scalar as a string key's free text, a list's too: the scene reader's own
  // check of the list refuses it instead.
  const auto it = index_.find(path);
  if (value.is_array() && it != index_.end() && params_[it->second].kind == Kind::String) {
    Loader(*this, source_name, false).walk(path, YAML::Load(text), 0);
  }
  return text;
}

// ---- queries
// -----------------------------------------------------------------------------------------------

bool ParamTable::has(const std::string& path) const { return index_.count(path) != 0; }

std::vector<std::string> ParamTable::keys() const {
  std::vector<std::string> out;
  out.reserve(params_.size());
  for (const auto& p : params_) out.push_back(p.path);
  return out;
}

bool ParamTable::isDefault(const std::string& path) const {
  const auto it = index_.find(path);
  if (it == index_.end()) throw std::logic_error(fmt::format("ParamTable: unknown key '{}'", path));
  const Param& p = params_[it->second];
  return current(p) == p.def;
}

namespace {

nlohmann::json::json_pointer pointerOf(const std::string& path) {
  std::string s = "/" + path;
  std::replace(s.begin(), s.end(), '.', '/');
  return nlohmann::json::json_pointer(s);
}

template <typename V>
nlohmann::json valueJson(const V& v) {
  return std::visit([](const auto& x) { return nlohmann::json(x); }, v);
}

}  // namespace

nlohmann::json ParamTable::toJson() const {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& p : params_) j[pointerOf(p.path)] = valueJson(current(p));
  return j;
}

nlohmann::json ParamTable::describeJson() const {
  static const char* const kTypeNames[] = {"real", "int", "bool", "choice", "string", "real_list", "duration"};
  nlohmann::json j = nlohmann::json::object();
  for (const auto& p : params_) {
    nlohmann::json leaf;
    leaf["type"] = kTypeNames[static_cast<int>(p.kind)];
    leaf["value"] = valueJson(current(p));
    leaf["default"] = valueJson(p.def);
    leaf["unit"] = p.unit;
    switch (p.kind) {
      case Kind::Real:
      case Kind::Duration:
      case Kind::RealList:
        leaf["range"] = {boundJson(p.lo), boundJson(p.hi)};
        break;
      case Kind::Int:
        leaf["range"] = {p.ilo, p.ihi};
        break;
      case Kind::Choice:
        leaf["range"] = p.choices;
        break;
      case Kind::Bool:
      case Kind::String:
        leaf["range"] = nullptr;
        break;
    }
    if (p.kind == Kind::RealList) {
      leaf["length"] = {p.min_len, p.max_len == kUnboundedLength ? nlohmann::json(nullptr) : nlohmann::json(p.max_len)};
    }
    leaf["description"] = p.description;
    j[pointerOf(p.path)] = leaf;
  }
  return j;
}

std::string ParamTable::describe() const {
  const auto show = [](const Param& p, const Value& v) -> std::string {
    switch (p.kind) {
      case Kind::Real:
      case Kind::Duration:
        return fmt::format("{}", std::get<double>(v));
      case Kind::Int:
        return fmt::format("{}", std::get<long long>(v));
      case Kind::Bool:
        return std::get<bool>(v) ? "true" : "false";
      case Kind::Choice:
        return std::get<std::string>(v);
      case Kind::String:
        // Quoted so that an empty string or trailing spaces are visible.
        return fmt::format("'{}'", std::get<std::string>(v));
      case Kind::RealList:
        return fmt::format("[{}]", fmt::join(std::get<std::vector<double>>(v), ", "));
    }
    return "";
  };
  const auto range = [](const Param& p) -> std::string {
    switch (p.kind) {
      case Kind::Real:
      case Kind::Duration:
        return rangeText(p.lo, p.hi, "");
      case Kind::Int:
        return fmt::format("[{}, {}]", p.ilo, p.ihi);
      case Kind::RealList: {
        const std::string len = p.max_len == kUnboundedLength ? fmt::format("{}..", p.min_len)
                                                              : fmt::format("{}..{}", p.min_len, p.max_len);
        return fmt::format("{}, len {}", rangeText(p.lo, p.hi, ""), len);
      }
      case Kind::Bool:
        return "true|false";
      case Kind::Choice:
        return fmt::format("{}", fmt::join(p.choices, "|"));
      case Kind::String:
        return "-";
    }
    return "";
  };

  constexpr size_t kColumns = 6;  // key, value, unit, range, default, description
  using Row = std::array<std::string, kColumns>;
  std::vector<std::pair<bool, Row>> rows;
  rows.push_back({false, Row{"key", "value", "unit", "range", "default", "description"}});
  for (const auto& p : params_) {
    const Value v = current(p);
    rows.push_back({!(v == p.def),
                    Row{p.path, show(p, v), p.unit.empty() ? "-" : p.unit, range(p), show(p, p.def), p.description}});
  }
  std::array<size_t, kColumns> width{};
  for (const auto& row : rows) {
    for (size_t c = 0; c < kColumns; ++c) width[c] = std::max(width[c], displayWidth(row.second[c]));
  }
  std::string out;
  for (const auto& [changed, row] : rows) {
    std::string line = changed ? "* " : "  ";
    for (size_t c = 0; c < kColumns; ++c) {
      line += row[c];
      if (c + 1 < kColumns) line += std::string(width[c] - displayWidth(row[c]) + 2, ' ');
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    out += line + "\n";
  }
  return out;
}

void ParamTable::resetToDefaults() {
  origins_.clear();
  for (const auto& p : params_) store(p, p.def);
}

nlohmann::json ParamTable::defaultsJson() const {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& p : params_) j[pointerOf(p.path)] = valueJson(p.def);
  return j;
}

std::string ParamTable::origin(const std::string& path) const {
  const auto it = index_.find(path);
  if (it == index_.end() || it->second >= origins_.size()) return "";
  return origins_[it->second];
}

}  // namespace gso
