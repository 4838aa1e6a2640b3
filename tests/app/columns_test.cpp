// The README documents the columns of trace.csv with the output of `gso columns`; this keeps the two equal.
#include <gtest/gtest.h>

#include <string>

#include "support/test_files.h"

namespace {

std::string stdoutOf(const std::string& args) {
  const auto r = gso::testing_support::runCommand(std::string(GSO_EXE) + " " + args + " 2>/dev/null");
  EXPECT_EQ(r.status, 0) << args;
  return r.output;
}

TEST(Columns, TheReadmeTableIsTheSchema) {
  const std::string scene = "scenes/sphere_homeokinetic.yaml";
  const std::string readme = gso::testing_support::readFile(std::string(GSO_SOURCE_DIR) + "/README.md");
  const std::string begin = "<!-- gso columns " + scene + " --markdown -->\n";
  const std::string end = "<!-- end of gso columns -->";
  const size_t a = readme.find(begin);
  ASSERT_NE(a, std::string::npos) << "README.md has no " << begin;
  const size_t b = readme.find(end, a);
  ASSERT_NE(b, std::string::npos);
  const std::string documented = readme.substr(a + begin.size(), b - a - begin.size());
  EXPECT_EQ(documented, stdoutOf("columns " + std::string(GSO_SOURCE_DIR) + "/" + scene + " --markdown"))
      << "regenerate the README table with: build/gso columns " << scene << " --markdown";
}

// ... and docs/records.md what a run's summary and the tables hold with the output of `gso metrics`.
TEST(Columns, TheDocumentedMetricTableIsTheMetricTable) {
  const std::string readme = gso::testing_support::readFile(std::string(GSO_SOURCE_DIR) + "/docs/records.md");
  const std::string begin = "<!-- gso metrics --markdown -->\n";
  const std::string end = "<!-- end of gso metrics -->";
  const size_t a = readme.find(begin);
  ASSERT_NE(a, std::string::npos) << "docs/records.md has no " << begin;
  const size_t b = readme.find(end, a);
  ASSERT_NE(b, std::string::npos);
  EXPECT_EQ(readme.substr(a + begin.size(), b - a - begin.size()), stdoutOf("metrics --markdown"))
      << "regenerate the table in docs/records.md with: build/gso metrics --markdown";
  EXPECT_NE(stdoutOf("metrics").find("mean_speed\tm/s\tmeta.json; summary.csv, runs.csv; summary.json, cells.csv\t"),
            std::string::npos);
}

TEST(Columns, ListsTheBarrelsTwoSensors) {
  const std::string out = stdoutOf("columns " + std::string(GSO_SOURCE_DIR) + "/scenes/barrel_sine.yaml");
  EXPECT_NE(out.find("x0..x1\t-\t"), std::string::npos) << out;
  EXPECT_NE(out.find("slider0..slider1\tm\t"), std::string::npos) << out;
}

}  // namespace
