#include "store/run_dirs.h"

#include <algorithm>

#include <fmt/format.h>

namespace gso::store {

std::string runDirName(long long index, long long runs) {
  const int width = std::max<int>(3, static_cast<int>(std::to_string(std::max(0LL, runs - 1)).size()));
  return fmt::format("run-{:0{}}", index, width);
}

}  // namespace gso::store
