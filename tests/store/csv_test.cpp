#include "store/csv.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include <gtest/gtest.h>

#include "core/error.h"
#include "support/test_files.h"

namespace gso::store {
namespace {

namespace fs = std::filesystem;

// A file in a fresh directory per test, so the path (and the messages that name it) are known.
std::string writeCsv(const std::string& test, const std::string& text) {
  const fs::path p = gso::testing_support::freshDir("gso_csv_", test) / "in.csv";
  std::ofstream(p, std::ios::binary) << text;
  return p.string();
}

const auto errorOf = testing_support::errorOf<UserError>;

TEST(Csv, ReadsColumnsByName) {
  const std::string f = writeCsv("plain", "t,a,b\n0,1,2\n0.5,-3e2,4.25\n");
  auto c = readColumns(f, {"b", "t"}, {"a", "absent"}, NonFinite::Reject);
  EXPECT_EQ(c.size(), 3u);
  EXPECT_EQ(c["t"], (std::vector<double>{0.0, 0.5}));
  EXPECT_EQ(c["a"], (std::vector<double>{1.0, -300.0}));
  EXPECT_EQ(c["b"], (std::vector<double>{2.0, 4.25}));
  EXPECT_EQ(c.count("absent"), 0u);
}

TEST(Csv, AcceptsCrlfLineEndsAByteOrderMarkBlankLinesAndSpaces) {
  const std::string f = writeCsv("crlf_bom", "\xEF\xBB\xBFt, x0 \r\n0,1\r\n\r\n 1 , +2\r\n3,4\r\n");
  auto c = readColumns(f, {"t", "x0"}, {}, NonFinite::Reject);
  EXPECT_EQ(c["t"], (std::vector<double>{0.0, 1.0, 3.0}));
  EXPECT_EQ(c["x0"], (std::vector<double>{1.0, 2.0, 4.0}));
  CsvReader csv(f);
  EXPECT_EQ(csv.header(), (std::vector<std::string>{"t", "x0"}));
  ASSERT_TRUE(csv.next());
  ASSERT_TRUE(csv.next());
  EXPECT_EQ(csv.line(), 4) << "line numbers count the blank line";
}

// A last row without its line end was cut short (a killed writer, a full disk): its last number may be too.
TEST(Csv, ALastRowWithoutALineEndIsRefused) {
  const std::string f = writeCsv("cut", "x0,x1\n0,1\n0,0.12");
  EXPECT_EQ(errorOf([&] { readColumns(f, {"x0"}, {}, NonFinite::Reject); }),
            f + ":3: the last row has no line end (a file cut short?)");
  EXPECT_EQ(readColumns(writeCsv("cut_blank", "x0\n1\n  "), {"x0"}, {}, NonFinite::Reject)["x0"],
            (std::vector<double>{1.0}))
      << "trailing blanks are not a row";
}

// No file makes the reader hold more than a line of 1 MiB or a header of 4096 columns.
TEST(Csv, HugeLinesAndHeadersAreRefusedBeforeTheyFillMemory) {
  const std::string wide = writeCsv("wide", std::string("x0") + std::string(5000 * 3, ',') + "\n");
  EXPECT_EQ(errorOf([&] { CsvReader c(wide); }), wide + ":1: 15001 columns; gso reads files of at most 4096");
  const std::string longline = writeCsv("long", "x0\n" + std::string(2 << 20, '1') + "\n");
  CsvReader c(longline);
  EXPECT_EQ(errorOf([&] { c.next(); }), longline + ":2: the line is longer than 1048576 bytes");
  const std::string nul = writeCsv("nul", std::string("x0\n1\0002\n", 7));
  EXPECT_EQ(errorOf([&] { readColumns(nul, {"x0"}, {}, NonFinite::Reject); }),
            nul + ":2: column 'x0' value '1\\x002' is not a number");
}

TEST(Csv, ARaggedRowNamesTheLineAndTheMissingColumn) {
  const std::string f = writeCsv("ragged", "x0,x1,x2\n0,0,1\n0,0\n");
  EXPECT_EQ(errorOf([&] { readColumns(f, {"x0"}, {}, NonFinite::Reject); }),
            f + ":3: missing column 'x2' (the row has 2 cells, the header 3)");
  const std::string g = writeCsv("long_row", "x0,x1\n0,0\n0,0,5\n");
  EXPECT_EQ(errorOf([&] { readColumns(g, {"x0"}, {}, NonFinite::Reject); }),
            g + ":3: 3 cells, the header has 2 columns");
}

TEST(Csv, AMissingColumnIsNamed) {
  const std::string f = writeCsv("missing", "t,x0\n0,1\n");
  EXPECT_EQ(errorOf([&] { readColumns(f, {"t", "x1"}, {}, NonFinite::Reject); }), f + ":1: no column 'x1'");
}

TEST(Csv, NanAndInfAreRejectedOrAcceptedAsAsked) {
  const std::string f = writeCsv("nan", "t,x0,x1\n0,0,1\n1,0,nan\n2,-inf,1\n");
  EXPECT_EQ(errorOf([&] {
              readColumns(f, {"t", "x1"}, {}, NonFinite::Reject);
            }),
            f + ":3: column 'x1' value 'nan' is not a finite number");
  EXPECT_EQ(errorOf([&] { readColumns(f, {"x0"}, {}, NonFinite::Reject); }),
            f + ":4: column 'x0' value '-inf' is not a finite number");
  auto c = readColumns(f, {"x0", "x1"}, {}, NonFinite::Accept);
  EXPECT_TRUE(std::isnan(c["x1"][1]));
  EXPECT_EQ(c["x0"][2], -INFINITY);
}

TEST(Csv, EmptyCellsAndTextAreErrorsOnlyInTheColumnsRead) {
  const std::string f = writeCsv("text", "t,label,x0,x1\n0,a,1,\n1,b,2.5x,3\n");
  EXPECT_EQ(errorOf([&] { readColumns(f, {"x1"}, {}, NonFinite::Accept); }),
            f + ":2: column 'x1' is empty, expected a number");
  EXPECT_EQ(errorOf([&] { readColumns(f, {"x0"}, {}, NonFinite::Accept); }),
            f + ":3: column 'x0' value '2.5x' is not a number");
  EXPECT_EQ(readColumns(f, {"t"}, {}, NonFinite::Reject)["t"], (std::vector<double>{0.0, 1.0}));
}

TEST(Csv, BadFilesAndHeaders) {
  const std::string dir = gso::testing_support::freshDir("gso_csv_", "bad_files").string();
  EXPECT_EQ(errorOf([&] { CsvReader c(dir + "/nope.csv"); }),
            "cannot read '" + dir + "/nope.csv': No such file or directory");
  EXPECT_EQ(errorOf([&] { CsvReader c(dir); }), "cannot read '" + dir + "': Is a directory");
  const std::string empty = writeCsv("empty", "");
  EXPECT_EQ(errorOf([&] { CsvReader c(empty); }), empty + ": empty file, expected a header row");
  const std::string twice = writeCsv("twice", "t,x0,x0\n");
  EXPECT_EQ(errorOf([&] { CsvReader c(twice); }), twice + ":1: column 'x0' appears twice (columns 2 and 3)");
}

TEST(Csv, AHeaderOnlyFileGivesEmptyColumns) {
  const std::string f = writeCsv("header_only", "t,x0\r\n");
  auto c = readColumns(f, {"t", "x0"}, {}, NonFinite::Reject);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_TRUE(c["t"].empty());
}

}  // namespace
}  // namespace gso::store
