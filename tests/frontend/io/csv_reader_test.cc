#include "frontend/io/csv_reader.h"

#include "frontend/io/input_error.h"
#include "tests/support/sample_run.h"

#include <gtest/gtest.h>

#include <fstream>

namespace stripeslam {
namespace {

std::string WriteText(const std::string& name, const std::string& text) {
  const std::string path = testing::TemporaryFolder("csv") + "/" + name;
  std::ofstream(path) << text;
  return path;
}

TEST(ParseFiniteDouble, RejectsJunkNanAndInf) {
  double v = 0;
  EXPECT_TRUE(ParseFiniteDouble("1e-3", &v));
  EXPECT_DOUBLE_EQ(v, 1e-3);
  EXPECT_FALSE(ParseFiniteDouble("nan", &v));
  EXPECT_FALSE(ParseFiniteDouble("inf", &v));
  EXPECT_FALSE(ParseFiniteDouble("-Infinity", &v));
  EXPECT_FALSE(ParseFiniteDouble("1.5x", &v));
  EXPECT_FALSE(ParseFiniteDouble("", &v));
  int64_t i = 0;
  EXPECT_TRUE(ParseInt64("1403636579763555584", &i));
  EXPECT_EQ(i, 1403636579763555584LL);
  EXPECT_FALSE(ParseInt64("12.5", &i));
}

TEST(ExpectHeader, AllowsAppendedColumnsButNotMissingOrRenamedOnes) {
  const std::vector<std::string> expected = {"timestamp [ns]", "v [m/s]"};
  const auto header_of = [](const std::string& name, const std::string& h) {
    return ReadCsvFile(WriteText(name, "#" + h + "\n1,2,3\n"));
  };
  EXPECT_NO_THROW(
      ExpectHeader(header_of("a.csv", "timestamp [ns],v [m/s],x"), expected));
  EXPECT_THROW(
      ExpectHeader(header_of("b.csv", "timestamp [ns],v [mm/s],x"), expected),
      InputError);
  EXPECT_THROW(
      ExpectHeader(header_of("c.csv", "v [m/s],timestamp [ns],x"), expected),
      InputError);
  const CsvFile short_header =
      ReadCsvFile(WriteText("d.csv", "#timestamp [ns]\n1\n"));
  EXPECT_THROW(ExpectHeader(short_header, expected), InputError);
}

TEST(ReadCsvFile, SkipsBlankAndCommentLines) {
  const CsvFile csv = ReadCsvFile(
      WriteText("a.csv", "# timestamp [ns], v [m/s]\n\n1,2\n# note\n3,4\n"));
  ASSERT_EQ(csv.header.size(), 2u);
  EXPECT_EQ(csv.header[0], "timestamp [ns]");
  ASSERT_EQ(csv.rows.size(), 2u);
  EXPECT_EQ(csv.rows[1].line, 5);
}

TEST(ReadCsvFile, TruncatedRowNamesTheLine) {
  const std::string path = WriteText("b.csv", "#a,b,c\n1,2,3\n4,5\n");
  try {
    ReadCsvFile(path);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 3);
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos);
  }
}

TEST(ReadCsvFile, MissingFileAndMissingHeader) {
  EXPECT_THROW(ReadCsvFile("/nonexistent/x.csv"), InputError);
  EXPECT_THROW(ReadCsvFile(WriteText("c.csv", "1,2\n")), InputError);
  EXPECT_THROW(ReadCsvFile(WriteText("d.csv", "")), InputError);
}

}  // namespace
}  // namespace stripeslam
