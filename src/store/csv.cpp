#include "store/csv.h"

#include <algorithm>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>

#include <fmt/format.h>

#include "core/error.h"
#include "core/quote.h"

namespace gso::store {

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// A trailing comma makes a last, empty cell: the row then still matches a header written the same way.
void split(std::string_view line, std::vector<std::string_view>& cells) {
  cells.clear();
  size_t start = 0;
  for (;;) {
    const size_t comma = line.find(',', start);
    if (comma == std::string_view::npos) {
      cells.push_back(trim(line.substr(start)));
      return;
    }
    cells.push_back(trim(line.substr(start, comma - start)));
    start = comma + 1;
  }
}

bool blank(std::string_view s) { return trim(s).empty(); }

void stripCarriageReturn(std::string& line) {
  if (!line.empty() && line.back() == '\r') line.pop_back();
}

std::string columnLabel(const std::vector<std::string>& header, size_t i) {
  return header[i].empty() ? fmt::format("column {} (unnamed)", i + 1) : fmt::format("column '{}'", header[i]);
}

}  // namespace

// Reads one line into `text` (without its '\n'), at most kMaxLineBytes; false at the end of the file.
// `ended` says whether the line had its '\n' (a last line without one was cut short, or written by hand).
bool CsvReader::readLine(bool& ended) {
  text_.clear();
  ended = false;
  for (;;) {
    if (pos_ == len_) {
      len_ = static_cast<size_t>(in_.rdbuf()->sgetn(buf_.data(), static_cast<std::streamsize>(buf_.size())));
      pos_ = 0;
      if (len_ == 0) return !text_.empty();
    }
    const char* start = buf_.data() + pos_;
    const void* nl = std::memchr(start, '\n', len_ - pos_);
    const size_t take = nl ? static_cast<size_t>(static_cast<const char*>(nl) - start) : len_ - pos_;
    if (text_.size() + take > kMaxLineBytes) {
      throw UserError(fmt::format("{}:{}: the line is longer than {} bytes", file_, line_ + 1, kMaxLineBytes));
    }
    text_.append(start, take);
    pos_ += take;
    if (nl) {
      ++pos_;
      ended = true;
      return true;
    }
  }
}

CsvReader::CsvReader(const std::string& file) : file_(file) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) throw UserError("cannot read '" + file + "': Is a directory");
  if (std::filesystem::exists(file, ec) && !std::filesystem::is_regular_file(file, ec)) {
    throw UserError("cannot read '" + file + "': not a regular file");
  }
  in_.open(file, std::ios::binary);
  if (!in_) throw UserError("cannot read '" + file + "': " + std::strerror(errno));
  bool ended = false;
  if (!readLine(ended)) throw UserError(file + ": empty file, expected a header row");
  line_ = 1;
  if (text_.compare(0, 3, "\xEF\xBB\xBF") == 0) text_.erase(0, 3);
  stripCarriageReturn(text_);
  if (blank(text_)) throw UserError(file + ":1: empty header row, expected column names");
  split(text_, cells_);
  if (cells_.size() > kMaxColumns) {
    throw UserError(fmt::format("{}:1: {} columns; gso reads files of at most {}", file, cells_.size(), kMaxColumns));
  }
  for (const std::string_view name : cells_) {
    const int earlier = find(std::string(name));
    if (!name.empty() && earlier >= 0) {
      throw UserError(fmt::format("{}:1: column '{}' appears twice (columns {} and {})", file, name, earlier + 1,
                                  header_.size() + 1));
    }
    if (!name.empty()) index_.emplace(std::string(name), static_cast<int>(header_.size()));
    header_.emplace_back(name);
  }
  cells_.clear();
}

int CsvReader::find(const std::string& name) const {
  const auto it = index_.find(name);
  return it == index_.end() ? -1 : it->second;
}

int CsvReader::require(const std::string& name) const {
  const int c = find(name);
  if (c < 0) throw UserError(fmt::format("{}:1: no column '{}'", file_, name));
  return c;
}

bool CsvReader::next() {
  bool ended = false;
  while (readLine(ended)) {
    ++line_;
    if (!ended && !blank(text_)) {
      throw UserError(fmt::format("{}:{}: the last row has no line end (a file cut short?)", file_, line_));
    }
    stripCarriageReturn(text_);
    if (blank(text_)) continue;
    split(text_, cells_);
    if (cells_.size() < header_.size()) {
      throw UserError(fmt::format("{}:{}: missing {} (the row has {} cells, the header {})", file_, line_,
                                  columnLabel(header_, cells_.size()), cells_.size(), header_.size()));
    }
    if (cells_.size() > header_.size()) {
      throw UserError(
          fmt::format("{}:{}: {} cells, the header has {} columns", file_, line_, cells_.size(), header_.size()));
    }
    return true;
  }
  cells_.clear();
  return false;
}

std::string_view CsvReader::cell(int column) const {
  GSO_CHECK(column >= 0 && static_cast<size_t>(column) < cells_.size(), "a CSV column outside the current row");
  return cells_[static_cast<size_t>(column)];
}

double CsvReader::number(int column, NonFinite non_finite) const {
  const std::string_view text = cell(column);
  auto where = [&] {
    return fmt::format("{}:{}: {}", file_, line_, columnLabel(header_, static_cast<size_t>(column)));
  };
  if (text.empty()) throw UserError(where() + " is empty, expected a number");
  // from_chars, unlike strtod, ignores the locale; it does not take the '+' that some writers put.
  const char* first = text.data();
  const char* last = text.data() + text.size();
  if (*first == '+' && text.size() > 1 && first[1] != '-') ++first;
  double v = 0.0;
  const auto [end, ec] = std::from_chars(first, last, v);
  if (ec == std::errc::result_out_of_range) {
    throw UserError(fmt::format("{} value {} is out of the range of a double", where(), quoteValue(text)));
  }
  if (ec != std::errc() || end != last) {
    throw UserError(fmt::format("{} value {} is not a number", where(), quoteValue(text)));
  }
  if (non_finite == NonFinite::Reject && !std::isfinite(v)) {
    throw UserError(fmt::format("{} value {} is not a finite number", where(), quoteValue(text)));
  }
  return v;
}

std::map<std::string, std::vector<double>> readColumns(const std::string& file, const std::vector<std::string>& names,
                                                       const std::vector<std::string>& optional, NonFinite non_finite) {
  CsvReader csv(file);
  std::map<std::string, std::vector<double>> out;
  std::vector<std::pair<int, std::vector<double>*>> wanted;
  for (const std::string& n : names) {
    if (!out.count(n)) wanted.emplace_back(csv.require(n), &out[n]);
  }
  for (const std::string& n : optional) {
    const int c = csv.find(n);
    if (c >= 0 && !out.count(n)) wanted.emplace_back(c, &out[n]);
  }
  while (csv.next()) {
    for (const auto& [column, values] : wanted) values->push_back(csv.number(column, non_finite));
  }
  return out;
}

std::map<std::string, std::vector<double>> readTrace(const std::string& file, const TraceRequest& request) {
  CsvReader csv(file);
  std::map<std::string, std::vector<double>> out;
  struct Wanted {
    int column;
    std::vector<double>* values;
    NonFinite non_finite;
  };
  std::vector<Wanted> wanted;
  auto want = [&](const std::string& n, int column) {
    if (column < 0 || out.count(n)) return;
    const bool free = std::find(request.may_be_non_finite.begin(), request.may_be_non_finite.end(), n) !=
                      request.may_be_non_finite.end();
    wanted.push_back({column, &out[n], free ? NonFinite::Accept : NonFinite::Reject});
  };
  const int time = csv.require(request.time_column);
  want(request.time_column, time);
  for (const std::string& n : request.columns) want(n, csv.require(n));
  for (const std::string& n : request.optional) want(n, csv.find(n));
  double last_t = 0.0;
  size_t rows = 0;
  while (csv.next()) {
    for (const Wanted& w : wanted) w.values->push_back(csv.number(w.column, w.non_finite));
    const double t = out[request.time_column].back();
    if (rows > 0 && !(t > last_t)) {
      throw UserError(fmt::format("{}:{}: {} = {} does not follow the row before ({}): a trace's time increases", file,
                                  csv.line(), request.time_column, t, last_t));
    }
    last_t = t;
    ++rows;
  }
  if (rows < request.min_rows) {
    throw UserError(fmt::format("{}: {} data row{} after the header; at least {} are needed", file, rows,
                                rows == 1 ? "" : "s", request.min_rows));
  }
  return out;
}

}  // namespace gso::store
