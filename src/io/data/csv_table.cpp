// jointdyn/io/data/csv_table.cpp
#include "io/data/csv_table.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string_view>

#include <unordered_set>

#include "core/error.hpp"
#include "io/data/input_file.hpp"
#include "io/text/text.hpp"

namespace jointdyn::io {

int CsvTable::find(const std::string& name) const {
  for (size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return static_cast<int>(i);
  return -1;
}

std::string CsvTable::where(size_t row) const {
  return location(path, row < line_of_row.size() ? line_of_row[row] : 0);
}

namespace {
std::string printable(const std::string& s) {
  std::string o;
  for (unsigned char c : s) {
    if (o.size() > 40) {
      o += "...";
      break;
    }
    if (c >= 32 && c < 127) o += static_cast<char>(c);
    else {
      char b[8];
      std::snprintf(b, sizeof b, "\\x%02x", c);
      o += b;
    }
  }
  return o;
}
}  // namespace

namespace {
//! The header row's names (unquoted, checked), into t.
void read_header(std::string_view tl, char delim, const std::string& path, int line, CsvTable* t) {
  const std::string row(tl);
  const size_t count = static_cast<size_t>(std::count(row.begin(), row.end(), delim)) + 1;
  if (count > max_csv_columns())
    throw InputError(location(path, line), "header has " + std::to_string(count) + " columns, over the limit of " +
                                               std::to_string(max_csv_columns()) +
                                               " (raise it with JOINTDYN_MAX_CSV_COLUMNS=N)");
  std::unordered_set<std::string> seen;  // a set, not a scan of the names so far: linear in the columns
  seen.reserve(count);
  t->header.reserve(count);
  for (std::string h : split(row, delim)) {
    if (h.size() >= 2 && h.front() == '"' && h.back() == '"') h = h.substr(1, h.size() - 2);
    for (unsigned char c : h)
      if (c < 32 || c == 127)
        throw InputError(location(path, line), "header has a control character; expected column names like "
                                               "time_s,voltage_V,position_rad");
    if (h.empty()) throw InputError(location(path, line), "header has an empty column name");
    double dummy;
    if (parse_double(h, &dummy))
      throw InputError(location(path, line), "the first line \"" + printable(row) +
                                                 "\" looks like data; expected a header row of column names "
                                                 "(e.g. time_s,voltage_V,position_rad)");
    if (!seen.insert(h).second)
      throw InputError(location(path, line), "column '" + printable(h) + "' appears twice in the header");
    t->header.push_back(h);
  }
}
}  // namespace

CsvTable parse_csv(const std::string& text_in, const std::string& path, const CsvOptions& o) {
  CsvTable t;
  t.path = path;
  // Views into the text throughout: a row, its fields and the numbers are never copied.
  std::string_view text(text_in);
  if (text.size() >= 3 && static_cast<unsigned char>(text[0]) == 0xEF && static_cast<unsigned char>(text[1]) == 0xBB &&
      static_cast<unsigned char>(text[2]) == 0xBF)
    text.remove_prefix(3);
  if (text.find('\0') != std::string_view::npos) throw InputError(path, "not a text CSV file (contains NUL bytes)");
  // Rows are at most the line breaks (+1): room for them up front, so the columns never regrow.
  const size_t max_lines = std::min<size_t>(static_cast<size_t>(std::count(text.begin(), text.end(), '\n')) + 1,
                                            o.max_rows + 1);
  size_t pos = 0;
  int line = 0;
  bool have_header = false;
  char delim = o.delimiter;
  while (pos < text.size()) {
    size_t end = text.find('\n', pos);
    const bool terminated = end != std::string_view::npos;  // false: the file's last line, without a line break
    if (!terminated) end = text.size();
    std::string_view ln = text.substr(pos, end - pos);
    pos = end + 1;
    ++line;
    if (!ln.empty() && ln.back() == '\r') ln.remove_suffix(1);
    const std::string_view tl = trim_view(ln);
    if (tl.empty() || tl[0] == '#') continue;
    if (!have_header) {
      if (!delim) delim = tl.find(',') != std::string_view::npos ? ',' : tl.find(';') != std::string_view::npos ? ';'
                          : tl.find('\t') != std::string_view::npos ? '\t' : ',';
      read_header(tl, delim, path, line, &t);
      t.columns.assign(t.header.size(), {});
      for (auto& c : t.columns) c.reserve(max_lines);
      t.line_of_row.reserve(max_lines);
      t.header_line = line;
      have_header = true;
      continue;
    }
    const size_t fields = static_cast<size_t>(std::count(tl.begin(), tl.end(), delim)) + 1;
    // The truncated-line rule (issue 16): a data row must end with a line break. A last row
    // without one may have been cut anywhere, even inside a number ("0.00" of "0.0021"), so it is
    // refused whether or not its fields parse; and a last row with too few fields says so.
    if (!terminated)
      throw InputError(location(path, line), "the last row has no line break: the file looks truncated (was it "
                                             "still being written?); a complete CSV ends each row with a newline");
    if (fields != t.header.size()) {
      const bool last = pos >= text.size() || text.find_first_not_of(" \t\r\n", pos) == std::string_view::npos;
      const std::string truncated = last && fields < t.header.size() ? "; the last row is short: the file looks truncated" : "";
      std::string names;
      for (const auto& h : t.header) names += (names.empty() ? "" : ",") + h;
      throw InputError(location(path, line), "row has " + std::to_string(fields) + " fields; the header has " +
                                                 std::to_string(t.header.size()) + " (" + names + ")" + truncated);
    }
    if (t.rows() >= o.max_rows)
      throw InputError(location(path, line), "more than " + std::to_string(o.max_rows) + " rows; refusing to read");
    size_t start = 0;
    for (size_t c = 0; c < fields; ++c) {
      size_t stop = c + 1 == fields ? tl.size() : tl.find(delim, start);
      const std::string_view cell = trim_view(tl.substr(start, stop - start));
      start = stop + 1;
      double v;
      if (!parse_double(cell, &v))
        throw InputError(location(path, line), "column '" + t.header[c] + "': cannot parse \"" +
                                                   printable(std::string(cell)) + "\" as a number");
      if (!o.allow_nan && !std::isfinite(v))
        throw InputError(location(path, line), "column '" + t.header[c] + "': " + printable(std::string(cell)) +
                                                   " is not a finite number");
      t.columns[c].push_back(v);
    }
    t.line_of_row.push_back(line);
  }
  if (!have_header) throw InputError(location(path, 1), "empty CSV file; expected a header row and data rows");
  if (t.rows() < o.min_rows)
    throw InputError(location(path, line), "only " + std::to_string(t.rows()) + " data rows; expected at least " +
                                               std::to_string(o.min_rows));
  return t;
}

std::string read_text_file(const std::string& path) {
  return read_input_file(path, "data file", max_csv_bytes(), "JOINTDYN_MAX_CSV_BYTES");
}

CsvTable read_csv(const std::string& path, const CsvOptions& o) { return parse_csv(read_text_file(path), path, o); }

}  // namespace jointdyn::io
