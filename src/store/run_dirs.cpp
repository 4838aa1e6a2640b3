#include "store/run_dirs.h"

#include <algorithm>
#include <filesystem>

#include <fmt/format.h>

namespace gso::store {

std::string runDirName(long long index, long long runs) {
  const int width = std::max<int>(3, static_cast<int>(std::to_string(std::max(0LL, runs - 1)).size()));
  return fmt::format("run-{:0{}}", index, width);
}

std::string runLockPath(const std::string& batch_dir, const std::string& run_name) {
  return (std::filesystem::path(batch_dir) / kLockDir / run_name).string();
}

std::string batchLockPath(const std::string& batch_dir) {
  return (std::filesystem::path(batch_dir) / kLockDir / "batch").string();
}

std::string sweepLockPath(const std::string& sweep_dir) {
  return (std::filesystem::path(sweep_dir) / kLockDir / "sweep").string();
}

}  // namespace gso::store
