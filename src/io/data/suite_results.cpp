// jointdyn/io/data/suite_results.cpp
#include "io/data/suite_results.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>

#include "core/error.hpp"
#include "io/data/input_file.hpp"
#include "io/text/text.hpp"

namespace jointdyn::io {
namespace {

enum class Kind { Text, Number, Integer };

//! One CSV column: its name, how to print it and how to read it back.
struct Column {
  std::string name;
  Kind kind;
  std::function<std::string(const SuiteRow&)> get;
  std::function<void(SuiteRow*, double, const std::string&)> set;  // number (NaN if empty) and raw text
};

// Not computed (NaN) is an empty cell, so parse_results_csv refuses a "nan" cell (a baseline gate
// would pass on it) and an infinite value where one is never written (is_finite_column).
std::string num(double v) { return std::isnan(v) ? std::string() : format_double(v); }

//! Columns a result writes finite or empty: the estimates, the fit percentages, the objective. An
//! infinite max_rel_error (an estimate infinitely far off) or standard deviation is a real value.
bool is_finite_column(const std::string& name) {
  return name != "max_rel_error" && name != "tolerance_rel" && name != "time_s" &&
         (name.size() < 4 || name.compare(name.size() - 4, 4, "_std") != 0);
}

#define JD_TEXT(field) \
  Column { #field, Kind::Text, [](const SuiteRow& r) { return r.field; }, [](SuiteRow* r, double, const std::string& s) { r->field = s; } }
#define JD_NUM(field) \
  Column { #field, Kind::Number, [](const SuiteRow& r) { return num(r.field); }, [](SuiteRow* r, double v, const std::string&) { r->field = v; } }
#define JD_INT(field, type) \
  Column { #field, Kind::Integer, [](const SuiteRow& r) { return std::to_string(r.field); }, \
           [](SuiteRow* r, double v, const std::string&) { r->field = static_cast<type>(v); } }

const std::vector<Column>& columns() {
  static const std::vector<Column> c = {
      JD_TEXT(id),           JD_TEXT(data),          JD_INT(samples, long),
      JD_TEXT(status),       JD_TEXT(message),       JD_TEXT(warnings),  // issue 16: one block
      JD_NUM(fit_position_pct), JD_NUM(fit_velocity_pct), JD_NUM(fit_current_pct), JD_NUM(max_rel_error),
      JD_TEXT(max_rel_error_param), JD_NUM(tolerance_rel), JD_TEXT(truth_check), JD_TEXT(identifiable),
      JD_TEXT(undetermined), JD_INT(iterations, int), JD_INT(starts, int),      JD_NUM(reduced_chi2),
      JD_TEXT(termination),  JD_NUM(J),              JD_NUM(B),                 JD_NUM(R),
      JD_NUM(L),             JD_NUM(Kt),             JD_NUM(Ke),                JD_TEXT(design_status),
      JD_NUM(design_objective), JD_TEXT(design_objective_name), JD_TEXT(design_x), JD_NUM(time_s),
      // The drift block (issue 16): estimates' sigma, the combinations, what is determined. Keep
      // these last and together: is_estimate_column() and old files without them rely on it.
      JD_NUM(J_std), JD_NUM(B_std), JD_NUM(R_std), JD_NUM(L_std), JD_NUM(Kt_std), JD_NUM(Ke_std),
      JD_NUM(b0), JD_NUM(b0_std), JD_NUM(a1), JD_NUM(a1_std), JD_NUM(a0), JD_NUM(a0_std),
      JD_NUM(dc_gain), JD_NUM(dc_gain_std), JD_NUM(tau1), JD_NUM(tau1_std), JD_NUM(tau2), JD_NUM(tau2_std),
      JD_TEXT(determined),
      JD_TEXT(data_fingerprint),  // after the drift block (issue 26), optional
  };
  return c;
}
#undef JD_TEXT
#undef JD_NUM
#undef JD_INT

//! CSV quoting for text cells that hold a comma, a quote or a line break, or start with '#' (an
//! id "#a" unquoted at the start of a row would read back as a comment line).
std::string quote(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos && (s.empty() || s[0] != '#')) return s;
  std::string q = "\"";
  for (char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return q + "\"";
}

//! Split one CSV line with RFC 4180 quotes (no embedded line breaks). False on an open quote.
bool split_csv_line(const std::string& line, std::vector<std::string>* out) {
  out->clear();
  std::string cell;
  bool in_quotes = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char ch = line[i];
    if (in_quotes) {
      if (ch == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cell += '"';
        ++i;
      } else if (ch == '"') {
        in_quotes = false;
      } else {
        cell += ch;
      }
    } else if (ch == '"') {
      in_quotes = true;
    } else if (ch == ',') {
      out->push_back(cell);
      cell.clear();
    } else {
      cell += ch;
    }
  }
  out->push_back(cell);
  return !in_quotes;
}

}  // namespace

bool design_succeeded(const std::string& s) {
  return s == "converged" || s == "max_evaluations" || s == "roundoff_limited";
}

bool SuiteRow::failed() const {
  if (truth_check == "fail") return true;
  if (status != "converged") return true;
  if (!design_status.empty() && !design_succeeded(design_status)) return true;
  return false;
}

std::vector<std::string> SuiteRow::warning_list() const {
  std::vector<std::string> out;
  const std::string sep = kWarningSeparator;
  for (size_t pos = 0; pos < warnings.size();) {
    size_t end = warnings.find(sep, pos);
    if (end == std::string::npos) end = warnings.size();
    if (end > pos) out.push_back(warnings.substr(pos, end - pos));
    pos = end + sep.size();
  }
  return out;
}

bool is_optional_column(const std::string& name) {
  return name == "message" || name == "warnings" || name == "data_fingerprint";
}

std::string data_fingerprint(const std::vector<std::string>& paths) {
  std::string out;
  for (const auto& p : paths) {
    out += out.empty() ? "" : " ";
    const int fd = ::open(p.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
    struct stat st {};
    if (fd < 0 || ::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
      if (fd >= 0) ::close(fd);
      out += "-";
      continue;
    }
    uint64_t h = 14695981039346656037ull;  // FNV-1a 64
    unsigned long long size = 0;
    std::vector<unsigned char> buf(1 << 16);
    for (;;) {
      const ssize_t n = ::read(fd, buf.data(), buf.size());
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) break;
      for (ssize_t i = 0; i < n; ++i) h = (h ^ buf[static_cast<size_t>(i)]) * 1099511628211ull;
      size += static_cast<unsigned long long>(n);
    }
    ::close(fd);
    char b[48];
    std::snprintf(b, sizeof b, "%llu:%016llx", size, static_cast<unsigned long long>(h));
    out += b;
  }
  return out;
}

const std::vector<std::string>& suite_columns() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& c : columns()) n.push_back(c.name);
    return n;
  }();
  return names;
}

bool is_timing_column(const std::string& name) { return name == "time_s"; }

bool is_estimate_column(const std::string& name) {
  static const std::vector<std::string> names = {
      "J_std", "B_std",       "R_std", "L_std",   "Kt_std", "Ke_std",   "b0",   "b0_std", "a1",   "a1_std",
      "a0",    "a0_std",      "dc_gain", "dc_gain_std", "tau1", "tau1_std", "tau2", "tau2_std", "determined"};
  return std::find(names.begin(), names.end(), name) != names.end();
}

std::vector<RowEstimate> row_estimates(const SuiteRow& r) {
  const std::pair<const char*, std::pair<double, double>> q[] = {
      {"J", {r.J, r.J_std}},        {"B", {r.B, r.B_std}},        {"R", {r.R, r.R_std}},
      {"L", {r.L, r.L_std}},        {"Kt", {r.Kt, r.Kt_std}},     {"Ke", {r.Ke, r.Ke_std}},
      {"b0", {r.b0, r.b0_std}},     {"a1", {r.a1, r.a1_std}},     {"a0", {r.a0, r.a0_std}},
      {"dc_gain", {r.dc_gain, r.dc_gain_std}}, {"tau1", {r.tau1, r.tau1_std}}, {"tau2", {r.tau2, r.tau2_std}}};
  const std::vector<std::string> det = split(r.determined, ' ');
  std::vector<RowEstimate> out;
  for (const auto& [name, v] : q) {
    RowEstimate e;
    e.name = name;
    e.value = v.first;
    e.stddev = v.second;
    e.determined = std::find(det.begin(), det.end(), e.name) != det.end();
    out.push_back(e);
  }
  return out;
}

std::string format_sig(double v, int sig) {
  if (std::isnan(v)) return "-";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[48];
  const double a = std::abs(v);
  if (a != 0.0 && (a < 1e-2 || a >= 1e5)) {
    std::snprintf(buf, sizeof buf, "%.*e", sig - 1, v);
    // 1.482e-03 -> 1.482e-3, 1.5e+05 -> 1.5e5
    std::string t = buf;
    const auto e = t.find('e');
    std::string mant = t.substr(0, e), ex = t.substr(e + 1);
    const bool neg = ex[0] == '-';
    ex = ex.substr(1);
    while (ex.size() > 1 && ex[0] == '0') ex.erase(0, 1);
    return mant + "e" + (neg ? "-" : "") + ex;
  }
  // Fixed point with sig significant digits, trailing zeros kept (they are digits), never 2e+04.
  const int exponent = a == 0.0 ? 0 : static_cast<int>(std::floor(std::log10(a)));
  const int decimals = std::max(0, sig - 1 - exponent);
  if (exponent >= sig) {  // 20043.7 at 4 digits: 20040
    const double scale = std::pow(10.0, exponent - sig + 1);
    v = std::round(v / scale) * scale;
  }
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  const std::string t = buf;
  return t == "-0" ? "0" : t;
}

std::vector<std::string> row_cells(const SuiteRow& r) {
  std::vector<std::string> cells;
  for (const auto& c : columns()) cells.push_back(c.get(r));
  return cells;
}

void sort_rows(std::vector<SuiteRow>* rows) {
  std::stable_sort(rows->begin(), rows->end(), [](const SuiteRow& a, const SuiteRow& b) { return a.id < b.id; });
  for (size_t i = 1; i < rows->size(); ++i)
    if ((*rows)[i].id == (*rows)[i - 1].id)
      throw InputError("", "dataset id '" + (*rows)[i].id + "' appears twice");
}

std::string results_csv(std::vector<SuiteRow> rows) {
  sort_rows(&rows);
  std::string out;
  const auto& names = suite_columns();
  for (size_t i = 0; i < names.size(); ++i) out += (i ? "," : "") + names[i];
  out += "\n";
  for (const auto& r : rows) {
    const auto cells = row_cells(r);
    for (size_t i = 0; i < cells.size(); ++i) out += (i ? "," : "") + quote(cells[i]);
    out += "\n";
  }
  return out;
}

std::vector<SuiteRow> parse_results_csv(const std::string& text, const std::string& path) {
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  std::vector<int> col_of;  // column index in file -> index in columns()
  bool have_header = false;
  bool has_estimates = true;
  std::vector<SuiteRow> rows;
  std::vector<std::string> cells;
  const auto& cols = columns();
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line_no == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line = line.substr(3);
    if (trim(line).empty() || line[0] == '#') continue;
    if (!split_csv_line(line, &cells)) throw InputError(location(path, line_no), "unterminated quote");
    if (!have_header) {
      have_header = true;
      std::vector<bool> seen(cols.size(), false);
      for (size_t i = 0; i < cells.size(); ++i) {
        const std::string name = trim(cells[i]);
        const auto it = std::find(suite_columns().begin(), suite_columns().end(), name);
        if (it == suite_columns().end()) {
          const std::string hint = closest_match(name, suite_columns());
          throw InputError(location(path, line_no), "column " + std::to_string(i + 1) + " '" + name +
                                                        "' is not a bench results column" +
                                                        (hint.empty() ? "" : " (did you mean '" + hint + "'?)") +
                                                        "; is this a file written by `jointdyn bench --out`?");
        }
        const size_t k = static_cast<size_t>(it - suite_columns().begin());
        if (seen[k]) throw InputError(location(path, line_no), "column '" + name + "' appears twice");
        seen[k] = true;
        col_of.push_back(static_cast<int>(k));
      }
      // A file written before the drift block (issue 16) lacks all of it: it loads, without estimates.
      bool any_estimate = false;
      for (size_t k = 0; k < cols.size(); ++k)
        any_estimate = any_estimate || (seen[k] && is_estimate_column(cols[k].name));
      has_estimates = any_estimate;
      for (size_t k = 0; k < cols.size(); ++k)
        if (!seen[k] && !is_optional_column(cols[k].name) && (any_estimate || !is_estimate_column(cols[k].name)))
          throw InputError(location(path, line_no), "missing column '" + cols[k].name +
                                                        "' (written by a different jointdyn version?)");
      continue;
    }
    if (cells.size() != col_of.size())
      throw InputError(location(path, line_no), "expected " + std::to_string(col_of.size()) + " cells, found " +
                                                    std::to_string(cells.size()));
    SuiteRow r;
    r.has_estimates = has_estimates;
    for (size_t i = 0; i < cells.size(); ++i) {
      const Column& c = cols[static_cast<size_t>(col_of[i])];
      const std::string cell = c.kind == Kind::Text ? cells[i] : trim(cells[i]);
      double v = kSuiteNaN;
      if (c.kind != Kind::Text && !cell.empty() && !parse_double(cell, &v))
        throw InputError(location(path, line_no), "column '" + c.name + "': cannot parse \"" + cell + "\" as a number");
      if (c.kind == Kind::Number && (std::isnan(v) ? !cell.empty() : std::isinf(v) && is_finite_column(c.name)))
        throw InputError(location(path, line_no), "column '" + c.name + "': \"" + cell +
                                                      "\" is not a finite number (a value not computed is an empty cell)");
      // Integers (samples, iterations, starts) are counts: whole, and within an int's range (a larger
      // one is no count a run writes, and would not fit the field it is read into).
      if (c.kind == Kind::Integer && (cell.empty() || !std::isfinite(v) || v != std::floor(v) || std::fabs(v) > 2147483647.0))
        throw InputError(location(path, line_no), "column '" + c.name + "': \"" + cell +
                                                      "\" should be an integer (a count, at most 2147483647)");
      c.set(&r, v, cell);
    }
    if (r.id.empty()) throw InputError(location(path, line_no), "column 'id' is empty");
    rows.push_back(std::move(r));
  }
  if (!have_header) throw InputError(path, "empty results file (expected the header written by `jointdyn bench --out`)");
  return rows;
}

std::vector<SuiteRow> read_results_csv(const std::string& path) {
  return parse_results_csv(read_input_file(path, "results file", max_csv_bytes(), "JOINTDYN_MAX_CSV_BYTES"), path);
}

Json row_json(const SuiteRow& r) {
  Json j = Json::object();
  const auto cells = row_cells(r);
  const auto& cols = columns();
  for (size_t i = 0; i < cols.size(); ++i) {
    if (cols[i].kind == Kind::Text) {
      j[cols[i].name] = cells[i];
    } else {
      double v = kSuiteNaN;
      if (!cells[i].empty()) parse_double(cells[i], &v);
      if (cols[i].kind == Kind::Integer) j[cols[i].name] = static_cast<long>(v);
      else j[cols[i].name] = json_number(v);
    }
  }
  j["failed"] = r.failed();
  return j;
}

Json summary_json(const SuiteSummary& s) {
  return Json{{"datasets", s.datasets},
              {"with_truth", s.with_truth},
              {"truth_pass", s.truth_pass},
              {"truth_fail", s.truth_fail},
              {"converged", s.converged},
              {"identifiable", s.identifiable},
              {"designs", s.designs},
              {"designs_ok", s.designs_ok},
              {"failed", s.failed},
              {"errors", s.errors},
              {"regressed", s.regressed},
              {"with_warnings", s.with_warnings},
              {"samples", s.samples},
              {"min_fit_pct", json_number(s.min_fit_pct)},
              {"min_fit_id", s.min_fit_id},
              {"worst_rel_error", json_number(s.worst_rel_error)},
              {"worst_rel_error_id", s.worst_rel_error_id},
              {"cpu_time_s", s.cpu_time_s}};
}

Json comparison_json(const BaselineComparison& c) {
  auto list = [](const std::vector<BaselineFinding>& fs) {
    Json a = Json::array();
    for (const auto& f : fs)
      a.push_back({{"id", f.id},
                   {"field", f.field},
                   {"baseline", f.baseline},
                   {"current", f.current},
                   {"why", f.why},
                   {"rel", json_number(f.rel)},
                   {"z", json_number(f.z)}});
    return a;
  };
  Json drift = Json::array();
  for (const auto& d : c.largest_drift)
    drift.push_back({{"id", d.id},
                     {"field", d.field},
                     {"baseline", json_number(d.baseline)},
                     {"current", json_number(d.current)},
                     {"baseline_std", json_number(d.baseline_std)},
                     {"current_std", json_number(d.current_std)},
                     {"rel", json_number(d.rel)},
                     {"z", json_number(d.z)}});
  return Json{{"compared", c.compared},
              {"regressed", c.regressed()},
              {"regressions", list(c.regressions)},
              {"improvements", list(c.improvements)},
              {"new_ids", c.new_ids},
              {"missing_ids", c.missing_ids},
              {"missing_is_regression", c.missing_is_regression},
              {"drift_compared", c.drift_compared},
              {"drift_unchecked", c.drift_unchecked},
              {"largest_drift", drift}};
}

}  // namespace jointdyn::io
