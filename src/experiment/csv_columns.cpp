#include "experiment/csv_columns.h"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "core/error.h"

namespace gso::experiment {

std::map<std::string, std::vector<double>> readColumns(const std::string& file,
                                                       const std::vector<std::string>& names,
                                                       const std::vector<std::string>& optional) {
  std::ifstream in(file);
  if (!in) throw UserError("cannot read '" + file + "'");
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  {
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) header.push_back(cell);
  }
  std::vector<std::string> wanted;
  std::vector<int> index;
  for (const auto* list : {&names, &optional}) {
    for (const auto& n : *list) {
      const auto it = std::find(header.begin(), header.end(), n);
      if (it == header.end()) {
        if (list == &names) throw UserError(file + ":1: no column '" + n + "'");
        continue;
      }
      wanted.push_back(n);
      index.push_back(static_cast<int>(it - header.begin()));
    }
  }
  std::map<std::string, std::vector<double>> out;
  std::vector<double> cells;
  long long line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    cells.clear();
    const char* p = line.c_str();
    while (*p) {
      char* end = nullptr;
      cells.push_back(std::strtod(p, &end));
      if (end == p) throw UserError(fmt::format("{}:{}: not a number", file, line_no));
      p = *end == ',' ? end + 1 : end;
    }
    if (cells.size() != header.size()) {
      throw UserError(fmt::format("{}:{}: {} cells, header has {}", file, line_no, cells.size(), header.size()));
    }
    for (size_t k = 0; k < wanted.size(); ++k) out[wanted[k]].push_back(cells[index[k]]);
  }
  return out;
}

}  // namespace gso::experiment
