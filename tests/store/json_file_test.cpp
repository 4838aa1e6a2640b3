#include "store/json_file.h"

#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "support/test_files.h"

namespace gso::store {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
const auto userErrorOf = testing_support::errorOf<UserError>;

fs::path write(const fs::path& dir, const std::string& name, const std::string& text) {
  std::ofstream(dir / name, std::ios::binary) << text;
  return dir / name;
}

TEST(JsonFile, EveryBadFileIsNamedWithWhatIsWrong) {
  const fs::path d = gso::testing_support::freshDir("gso_json_", "bad");
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  EXPECT_EQ(userErrorOf([&] { readJsonFile(write(d, "deep.json", "{\"a\":" + deep + "}")); }),
            "'" + (d / "deep.json").string() + "' is nested deeper than 64 levels: not a gso file");
  EXPECT_THAT(userErrorOf([&] { readJsonFile(write(d, "cut.json", "{\"runs\": 4, \"fail")); }),
              HasSubstr("cut.json' is not valid JSON (syntax error while parsing"));
  EXPECT_THAT(userErrorOf([&] { readJsonFile(write(d, "empty.json", "")); }),
              HasSubstr("empty.json' is not valid JSON"));
  EXPECT_EQ(
      userErrorOf([&] { readJsonFile(write(d, "huge.json", "{\"t\": 2.1e308}")); }),
      "'" + (d / "huge.json").string() + "' holds a number a double cannot hold (number overflow parsing '2.1e308')");
  EXPECT_FALSE(readJsonFileIfValid(d / "huge.json").has_value()) << "an overflowing run file counts as damaged";
  EXPECT_EQ(userErrorOf([&] { readJsonFile(write(d, "array.json", "[1]")); }),
            "'" + (d / "array.json").string() + "' holds JSON, but not an object");
  fs::create_directory(d / "dir.json");
  EXPECT_EQ(userErrorOf([&] { readJsonFile(d / "dir.json"); }),
            "'" + (d / "dir.json").string() + "' is a directory, not a JSON file");
  EXPECT_THAT(userErrorOf([&] { readJsonFileIfValid(d / "dir.json"); }), HasSubstr("is a directory"));
  EXPECT_FALSE(readJsonFileIfValid(d / "cut.json").has_value()) << "a damaged run file counts as absent";
  EXPECT_FALSE(readJsonFileIfValid(d / "none.json").has_value());
  // A string holding brackets is not nesting.
  EXPECT_EQ(readJsonFile(write(d, "brackets.json", "{\"s\": \"" + std::string(1000, '[') + "\\\"\"}"))["s"]
                .get<std::string>()
                .size(),
            1001u);
}

}  // namespace
}  // namespace gso::store
