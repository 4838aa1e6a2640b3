#include "store/run_dirs.h"

#include <gtest/gtest.h>

namespace gso::store {
namespace {

TEST(RunDirs, ThreeDigitsUpToAThousandRunsThenTheWidthOfTheLastIndex) {
  EXPECT_EQ(runDirName(0, 1), "run-000");
  EXPECT_EQ(runDirName(7, 20), "run-007");
  EXPECT_EQ(runDirName(999, 1000), "run-999");
  EXPECT_EQ(runDirName(5, 1001), "run-0005");
  EXPECT_EQ(runDirName(1000, 1001), "run-1000");
  EXPECT_EQ(runDirName(42, 100000), "run-00042");
}

}  // namespace
}  // namespace gso::store
