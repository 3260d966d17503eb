// fuzz/fuzz_coefficients.cpp: libFuzzer target for the coefficient-list parser
// (io::parse_coefficients, used by --num/--den/--values and YAML lists) and io::parse_double.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "core/error.hpp"
#include "io/text/text.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto c = jointdyn::io::parse_coefficients(text, "--den");
    if (c.empty()) std::abort();  // documented: an empty list is an InputError
    for (double v : c)
      if (!std::isfinite(v)) std::abort();  // documented: only finite coefficients
  } catch (const jointdyn::InputError& e) {
    if (e.where() != "--den") std::abort();
  }
  double v = 0.0;
  if (jointdyn::io::parse_double(text, &v)) {
    // A number that parsed must print and parse back to the same value.
    double back = 0.0;
    const std::string s = jointdyn::io::format_double(v);
    if (!jointdyn::io::parse_double(s, &back)) std::abort();
    if (!(std::isnan(v) ? std::isnan(back) : back == v)) std::abort();
  }
  (void)jointdyn::io::split(text, ',');
  return 0;
}
