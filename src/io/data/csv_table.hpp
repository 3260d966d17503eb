// jointdyn/io/data/csv_table.hpp: a strict numeric CSV reader. One header row, then rows of numbers.
// Every problem is an InputError naming file:line and the column:
//   datasets/step_12V.csv:214: column 'omega_rad_s': cannot parse "1.2.3" as a number
#pragma once
#include <cstddef>
#include <string>
#include <vector>

namespace jointdyn::io {

struct CsvTable {
  std::string path;
  std::vector<std::string> header;          //!< column names as written (trimmed)
  std::vector<std::vector<double>> columns; //!< columns[c][r]
  std::vector<int> line_of_row;             //!< 1-based file line of each data row
  int header_line = 1;                      //!< 1-based file line of the header row
  size_t rows() const { return columns.empty() ? 0 : columns[0].size(); }
  //! Index of a column by exact name, or -1.
  int find(const std::string& name) const;
  //! "file:line" of data row r.
  std::string where(size_t row) const;
};

struct CsvOptions {
  char delimiter = 0;            //!< 0: detect from the header (',', ';' or tab)
  bool allow_nan = false;        //!< NaN/inf cells are errors unless allowed
  size_t max_rows = 50'000'000;  //!< refuse larger files
  size_t min_rows = 1;
};

//! Parse CSV text (path is used in messages only). Blank lines and lines starting with '#' are
//! skipped. Quoted header names ("time_s") are unquoted. A UTF-8 BOM is ignored.
//! Truncated files are refused: every data row must end with a line break (a last row without
//! one may be cut inside a number, so it is an error even when it parses), and a row with fewer
//! fields than the header is an error (the message says "truncated" when it is the last row).
CsvTable parse_csv(const std::string& text, const std::string& path, const CsvOptions& options = {});
//! A whole file's bytes, through read_input_file (io/data/input_file.hpp): InputError when it is not
//! a readable regular file or holds more than max_csv_bytes(). The header's columns are limited
//! to max_csv_columns().
std::string read_text_file(const std::string& path);
//! Read and parse a file.
CsvTable read_csv(const std::string& path, const CsvOptions& options = {});

}  // namespace jointdyn::io
