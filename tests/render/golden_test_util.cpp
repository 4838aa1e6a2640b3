#include "golden_test_util.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "render/golden.h"

namespace gso::render::testing {

std::string goldenDir() { return std::string(GSO_SOURCE_DIR) + "/tests/golden"; }

void expectMatchesGolden(const Image& actual, const std::string& name, int channel_tolerance, double min_fraction) {
  const std::string golden_path = goldenDir() + "/" + name;
  const std::string fail_dir = std::string(GSO_BINARY_DIR) + "/golden-failures";
  const std::string stem = std::filesystem::path(name).stem().string();
  const std::string actual_path = fail_dir + "/" + stem + "-actual.png";
  const std::string diff_path = fail_dir + "/" + stem + "-diff.png";
  auto saveFailure = [&](const Image* golden) {
    std::filesystem::create_directories(fail_dir);
    writePng(actual_path, actual);
    if (golden) writeDiffImage(diff_path, actual, *golden, channel_tolerance);
  };
  if (!std::filesystem::exists(golden_path)) {
    saveFailure(nullptr);
    ADD_FAILURE() << "golden image " << golden_path << " is missing; actual saved to " << actual_path
                  << "; create it with `gso golden --update`";
    return;
  }
  const Image golden = readPng(golden_path);
  const ImageCompare c = compareImages(actual, golden, channel_tolerance);
  if (!c.same_size || c.fraction_ok < min_fraction) {
    saveFailure(&golden);
    std::string recorded;
    std::ifstream mesa(goldenDir() + "/MESA_VERSION.txt");
    std::getline(mesa, recorded);
    ADD_FAILURE() << name << ": " << (c.same_size ? "" : "size differs; ") << 100.0 * c.fraction_ok
                  << " % of pixels within " << channel_tolerance << " (need " << 100.0 * min_fraction
                  << " %), max channel difference " << c.max_diff << "\n  actual: " << actual_path
                  << "\n  diff:   " << diff_path << "\n  golden: " << golden_path << " (made with " << recorded
                  << ")\n  if the change is intended, regenerate with `gso golden --update`";
  }
}

}  // namespace gso::render::testing
