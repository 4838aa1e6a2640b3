#include "render/video_interface.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <string>

namespace gso::render {
namespace {

namespace fs = std::filesystem;

// Where a header of the repository is, as the sources include it ("core/error.h", "render/image.h").
fs::path source(const std::string& header) {
  const fs::path root(GSO_SOURCE_DIR);
  return header.rfind("render/", 0) == 0 ? root / header : root / "src" / header;
}

// The module and the program must agree on every type that crosses between them: each repository header that a
// hashed header includes is hashed too, and so is core/error.h, whose exceptions the module throws to the program.
TEST(VideoInterface, TheFingerprintCoversEveryHeaderThatCrossesTheBoundary) {
  const std::set<std::string> hashed(std::begin(kVideoInterfaceFiles), std::end(kVideoInterfaceFiles));
  EXPECT_EQ(hashed.count("core/error.h"), 1u);
  EXPECT_EQ(hashed.count("render/video_api.h"), 1u);
  const std::regex include(R"re(^#include "((core|render)/[^"]+)")re");
  for (const std::string& header : hashed) {
    std::ifstream in(source(header));
    ASSERT_TRUE(in) << source(header);
    std::string line;
    std::smatch m;
    while (std::getline(in, line)) {
      if (std::regex_search(line, m, include)) {
        EXPECT_EQ(hashed.count(m[1].str()), 1u) << header << " includes " << m[1] << ", which is not fingerprinted";
      }
    }
  }
}

}  // namespace
}  // namespace gso::render
