// fuzz/fuzz_csv.cpp: libFuzzer target for the measurement CSV reader (io::parse_csv) and, when
// present, the measurement mapping on top of it (io/data/measurement.hpp: to_measurement,
// to_frequency_measurement with the default column names).
// Any input may be rejected with InputError; any other exception, crash or sanitizer report is a bug.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "core/error.hpp"
#include "io/data/csv_table.hpp"
#if __has_include("io/data/measurement.hpp")
#include "io/data/measurement.hpp"
#define JOINTDYN_FUZZ_MEASUREMENT 1
#endif

namespace {
void check_table(const jointdyn::io::CsvTable& t, bool allow_nan) {
  // Invariants of an accepted table: rectangular, one line number per row, finite unless allowed.
  if (t.header.empty() || t.columns.size() != t.header.size()) std::abort();
  for (const auto& c : t.columns) {
    if (c.size() != t.rows()) std::abort();
    if (!allow_nan)
      for (double v : c)
        if (!std::isfinite(v)) std::abort();
  }
  if (t.line_of_row.size() != t.rows()) std::abort();
  for (size_t r = 1; r < t.line_of_row.size(); ++r)
    if (t.line_of_row[r] <= t.line_of_row[r - 1]) std::abort();
  for (const auto& h : t.header)
    if (t.find(h) < 0) std::abort();
  if (t.rows() > 0) (void)t.where(t.rows() - 1);
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  for (int variant = 0; variant < 2; ++variant) {
    jointdyn::io::CsvOptions o;
    o.allow_nan = variant == 1;
    o.max_rows = 10000;
    try {
      const auto t = jointdyn::io::parse_csv(text, "fuzz.csv", o);
      check_table(t, o.allow_nan);
#ifdef JOINTDYN_FUZZ_MEASUREMENT
      if (!o.allow_nan) {
        const jointdyn::io::DataMapping map;
        if (jointdyn::io::is_frequency_header(t.header)) {
          const auto f = jointdyn::io::to_frequency_measurement(t, map);
          if (f.magnitude.size() != f.w_rad_s.size()) std::abort();
        } else {
          const auto m = jointdyn::io::to_measurement(t, map);
          if (m.voltage_V.size() != m.t_s.size()) std::abort();
        }
      }
#endif
    } catch (const jointdyn::InputError& e) {
      // Expected for bad input; the message must name the file.
      if (std::string(e.what()).rfind("fuzz.csv", 0) != 0) std::abort();
    }
  }
  return 0;
}
