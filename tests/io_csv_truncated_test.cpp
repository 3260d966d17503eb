// tests/io_csv_truncated_test.cpp: the truncated-line rule of io/data/csv_table.cpp (issue 16): every
// data row ends with a line break, and a short last row is called truncated.
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "io/data/csv_table.hpp"

namespace jointdyn {
namespace {

std::string error_of(const std::string& text) {
  try {
    io::parse_csv(text, "d.csv");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(CsvTruncated, LastRowWithoutLineBreakIsAnErrorEvenWhenItParses) {
  // "0.00" may be the start of "0.0021": a cut inside a number still parses, so the rule is the
  // missing line break, not the cell.
  const std::string e = error_of("time_s,voltage_V,position_rad\n0,1,0\n0.001,1,0.00");
  EXPECT_NE(e.find("d.csv:3: the last row has no line break: the file looks truncated"), std::string::npos) << e;
  // CRLF files end with "\r\n": complete.
  EXPECT_EQ(error_of("time_s,voltage_V\r\n0,1\r\n0.1,2\r\n"), "");
}

TEST(CsvTruncated, ShortLastRowSaysTruncated) {
  const std::string e = error_of("time_s,voltage_V,position_rad\n0,1,0\n0.001,1\n");
  EXPECT_NE(e.find("d.csv:3: row has 2 fields; the header has 3"), std::string::npos) << e;
  EXPECT_NE(e.find("truncated"), std::string::npos) << e;
  // A short row in the middle is an error too, but not called truncated.
  const std::string mid = error_of("time_s,voltage_V,position_rad\n0,1\n0.001,1,0\n");
  EXPECT_NE(mid.find("d.csv:2: row has 2 fields"), std::string::npos) << mid;
  EXPECT_EQ(mid.find("truncated"), std::string::npos) << mid;
}

TEST(CsvTruncated, TrailingBlankOrCommentWithoutLineBreakIsFine) {
  EXPECT_EQ(error_of("time_s,voltage_V\n0,1\n0.1,2\n# end"), "");
  EXPECT_EQ(error_of("time_s,voltage_V\n0,1\n0.1,2\n   "), "");
  EXPECT_EQ(io::parse_csv("time_s,voltage_V\n0,1\n0.1,2\n\n", "d.csv").rows(), 2u);
}

}  // namespace
}  // namespace jointdyn
