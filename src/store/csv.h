// The one CSV reader of gso: a header row of column names, then rows of numbers, as gso writes its traces
// and as other tools write sensor files. Accepts CRLF line ends, a UTF-8 byte order mark, blank lines
// (skipped) and spaces around cells; every row must have as many cells as the header, and the last one its
// line end (a row without one was cut short). Quoted cells are not supported. Lines are at most 1 MiB and
// rows at most 4096 cells, so no file can make the reader exhaust memory. Every error is a UserError naming
// the file, the line and the column.
#pragma once

#include <fstream>
#include <map>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace gso::store {

// Whether nan, inf and -inf are values. A trace holds inf where a quantity is undefined (phi_residual while
// C is zero); a sensor file or a robot pose must be finite.
enum class NonFinite { Reject, Accept };

// Reads a file row by row, so a long trace is never held as text.
class CsvReader {
 public:
  // Opens the file and reads the header. Throws for an unreadable or empty file and for a column name
  // that appears twice.
  explicit CsvReader(const std::string& file);

  const std::string& file() const { return file_; }
  const std::vector<std::string>& header() const { return header_; }
  // The column's index, or -1 when the header has no such column.
  int find(const std::string& name) const;
  // The column's index; throws "FILE:1: no column 'NAME'" when it is absent.
  int require(const std::string& name) const;

  // Moves to the next row that is not blank; false at the end of the file. Throws for a row with more or
  // fewer cells than the header.
  bool next();
  // 1-based line number of the current row (of the header before the first next()).
  long long line() const { return line_; }
  // The current row's cell in `column`, without surrounding spaces.
  std::string_view cell(int column) const;
  // The cell as a number; throws for an empty cell, text that is not a number, and (unless accepted)
  // nan or inf.
  double number(int column, NonFinite non_finite) const;

 private:
  static constexpr size_t kMaxLineBytes = 1 << 20;  // a trace row is about 2 kB
  static constexpr size_t kMaxColumns = 4096;       // a trace has about 80

  bool readLine(bool& ended);

  std::string file_;
  std::ifstream in_;
  std::vector<std::string> header_;
  std::unordered_map<std::string, int> index_;          // column name -> index
  std::vector<char> buf_ = std::vector<char>(1 << 16);  // read ahead of the current line
  size_t pos_ = 0, len_ = 0;
  std::string text_;                     // the current line
  std::vector<std::string_view> cells_;  // views into text_
  long long line_ = 0;
};

// The columns `names` (required) and those of `optional` that exist, by name, over all rows.
std::map<std::string, std::vector<double>> readColumns(const std::string& file, const std::vector<std::string>& names,
                                                       const std::vector<std::string>& optional, NonFinite non_finite);

// What a figure or an analysis reads of a trace, checked in one place so that every figure refuses the same
// input the same way: the columns (required, then optional ones that exist), every value finite except in the
// columns that may hold inf or nan (phi_residual while C is zero), the time column finite and increasing, and at
// least min_rows rows. Each refusal names the file, and the line where there is one.
struct TraceRequest {
  std::vector<std::string> columns;
  std::vector<std::string> optional;
  std::vector<std::string> may_be_non_finite;
  std::string time_column = "t";
  size_t min_rows = 2;  // a curve needs two points
};
std::map<std::string, std::vector<double>> readTrace(const std::string& file, const TraceRequest& request);

}  // namespace gso::store
