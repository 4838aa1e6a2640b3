// Reading named numeric columns of a trace (or any CSV with a header row).
#pragma once

#include <map>
#include <string>
#include <vector>

namespace gso::experiment {

// The columns `names` (required) and those of `optional` that exist, by name. Throws UserError naming the
// file, line and column for a missing required column, a non-number or a short row.
std::map<std::string, std::vector<double>> readColumns(const std::string& csv_file,
                                                       const std::vector<std::string>& names,
                                                       const std::vector<std::string>& optional = {});

}  // namespace gso::experiment
