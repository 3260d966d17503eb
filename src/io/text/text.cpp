// jointdyn/io/text/text.cpp
#include "io/text/text.hpp"
#include "io/text/values.hpp"

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "core/error.hpp"

namespace jointdyn::io {

namespace {
constexpr bool is_digit(char c) { return c >= '0' && c <= '9'; }
}  // namespace

std::string trim(const std::string& s) { return std::string(trim_view(s)); }

std::vector<std::string> split(const std::string& s, char delim) {
  std::vector<std::string> out;
  const std::string_view v(s);
  size_t start = 0;
  for (size_t i = 0; i <= v.size(); ++i) {
    if (i == v.size() || v[i] == delim) {
      out.emplace_back(trim_view(v.substr(start, i - start)));
      start = i + 1;
    }
  }
  return out;
}

bool parse_double(std::string_view text, double* out) {
  const std::string_view t = trim_view(text);
  if (t.empty() || t.size() > 64) return false;
  // Grammar check first: strtod alone would accept hex floats and "infinity" spellings. The
  // digits are gathered on the way for the exact fast path below.
  size_t i = 0;
  const bool negative = t[0] == '-';
  if (t[i] == '+' || t[i] == '-') ++i;
  size_t digits = 0, significant = 0;
  uint64_t mantissa = 0;
  long exponent = 0;  // of the last digit gathered
  auto gather = [&](char c, bool fraction) {
    if (significant == 0 && c == '0') {
      if (fraction) --exponent;
      return;
    }
    if (significant < 19) {
      mantissa = 10 * mantissa + static_cast<uint64_t>(c - '0');
      if (fraction) --exponent;
    } else if (!fraction) {
      ++exponent;
    }
    ++significant;
  };
  while (i < t.size() && is_digit(t[i])) gather(t[i++], false), ++digits;
  if (i < t.size() && t[i] == '.') {
    ++i;
    while (i < t.size() && is_digit(t[i])) gather(t[i++], true), ++digits;
  }
  bool number = digits > 0;
  if (number && i < t.size() && (t[i] == 'e' || t[i] == 'E')) {
    ++i;
    bool eneg = false;
    if (i < t.size() && (t[i] == '+' || t[i] == '-')) eneg = t[i++] == '-';
    size_t ed = 0;
    long e = 0;
    while (i < t.size() && is_digit(t[i])) e = std::min(10 * e + (t[i++] - '0'), 100000L), ++ed;
    number = ed > 0;
    exponent += eneg ? -e : e;
  }
  number = number && i == t.size();
  if (!number) {
    // The spelled-out values (no digits, so never a number above).
    char low[16];
    if (t.size() >= sizeof low) return false;
    for (size_t k = 0; k < t.size(); ++k) low[k] = static_cast<char>(std::tolower(static_cast<unsigned char>(t[k])));
    const std::string_view l(low, t.size());
    const double inf = std::numeric_limits<double>::infinity();
    if (l == "inf" || l == "+inf" || l == ".inf" || l == "+.inf" || l == "infinity") return *out = inf, true;
    if (l == "-inf" || l == "-.inf" || l == "-infinity") return *out = -inf, true;
    if (l == "nan" || l == ".nan") return *out = std::numeric_limits<double>::quiet_NaN(), true;
    return false;
  }
  // Clinger's fast path: at most 15 significant digits are an exact integer below 2^53 and
  // 10^k is exact for k <= 22, so one multiplication or division, rounded once, is the correctly
  // rounded value: the same bits as strtod and from_chars, for nearly every number a CSV holds.
  static constexpr double kPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                      1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
  if (significant <= 15 && exponent >= -22 && exponent <= 22) {
    const double m = static_cast<double>(mantissa);
    const double v = exponent >= 0 ? m * kPow10[exponent] : m / kPow10[-exponent];
    *out = negative ? -v : v;
    return true;
  }
  // std::from_chars rounds correctly, as glibc's strtod does, so the value is the same to the
  // bit; it takes no '+'. Out of range (overflow, underflow to a subnormal or 0) goes to strtod,
  // whose results there (+-inf, which validation then rejects by name; subnormals) are kept.
  const char* first = t.data() + (t[0] == '+' ? 1 : 0);
  const char* last = t.data() + t.size();
  double v = 0.0;
  const auto res = std::from_chars(first, last, v, std::chars_format::general);
  if (res.ec == std::errc() && res.ptr == last) return *out = v, true;
  char buf[72];
  std::memcpy(buf, t.data(), t.size());
  buf[t.size()] = '\0';
  errno = 0;
  char* end = nullptr;
  v = std::strtod(buf, &end);
  if (end != buf + t.size()) return false;
  *out = v;
  return true;
}

namespace {
// The space-separated words of s (runs of spaces between them; none at the ends).
std::vector<std::string> words(const std::string& s) {
  std::vector<std::string> out;
  size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && s[i] == ' ') ++i;
    if (i >= s.size()) break;
    size_t j = i;
    while (j < s.size() && s[j] != ' ') ++j;
    out.push_back(s.substr(i, j - i));
    i = j;
  }
  return out;
}
}  // namespace

std::vector<double> parse_coefficients(const std::string& text, const std::string& where) {
  std::string t = trim(text);
  if (!t.empty() && t.front() == '[') {
    if (t.back() != ']') throw InputError(where, "coefficient list \"" + text + "\" opens '[' but does not close it");
    t = t.substr(1, t.size() - 2);
  }
  for (char& c : t)
    if (c == ',' || c == ';' || c == '\t') c = ' ';
  std::vector<double> out;
  for (const std::string& tok : words(t)) {
    double v;
    if (!parse_double(tok, &v) || !std::isfinite(v))
      throw InputError(where, "coefficient " + std::to_string(out.size() + 1) + " \"" + tok +
                                  "\" is not a finite number (expected e.g. \"4e-6 0.002504 0.0125 0\")");
    out.push_back(v);
  }
  if (out.empty()) throw InputError(where, "empty coefficient list (expected numbers in descending powers of s)");
  return out;
}

bool is_grid_spec(const std::string& text) {
  const std::string t = trim(text);
  return t.rfind("log:", 0) == 0 || t.rfind("lin:", 0) == 0;
}

namespace {
// A list of values: "10,0.1,0.01" (commas, semicolons, tabs or spaces between; [..] around allowed).
// An empty entry ("1,,2") is an error, not skipped: it is a typo more often than not.
std::vector<double> parse_value_list(const std::string& text, const std::string& where) {
  std::string t = trim(text);
  const std::string example = " (expected numbers such as 10,0.1,0.01, or a grid log:1e-5:10:100 / lin:0.1:1:10)";
  if (!t.empty() && t.front() == '[') {
    if (t.back() != ']') throw InputError(where, "value list \"" + text + "\" opens '[' but does not close it");
    t = t.substr(1, t.size() - 2);
  }
  for (char& c : t)
    if (c == ';' || c == '\t') c = ',';
  std::vector<double> out;
  int index = 0;
  const std::vector<std::string> fields = split(t, ',');
  for (const std::string& field : fields) {
    const std::string f = trim(field);
    if (f.empty()) {
      if (fields.size() == 1) break;
      throw InputError(where, "value " + std::to_string(index + 1) + " of \"" + text + "\" is empty" + example);
    }
    for (const std::string& tok : words(f)) {  // "1 2 3" within a field
      double v;
      if (!parse_double(tok, &v) || !std::isfinite(v))
        throw InputError(where, "value " + std::to_string(index + 1) + " \"" + tok + "\" is not a finite number" + example);
      out.push_back(v);
      ++index;
    }
  }
  if (out.empty()) throw InputError(where, "no values" + example);
  return out;
}
}  // namespace

std::vector<double> parse_values(const std::string& text, const std::string& where) {
  if (!is_grid_spec(text)) return parse_value_list(text, where);
  const std::string t = trim(text);
  const bool log = t[1] == 'o';
  const std::string example = log ? "log:1e-5:10:100" : "lin:0.1:1:10";
  const std::vector<std::string> f = split(t.substr(4), ':');
  auto bad = [&](const std::string& why) {
    return InputError(where, "\"" + t + "\": " + why + " (expected " + (log ? "log" : "lin") +
                                 ":LO:HI:N, e.g. " + example + ")");
  };
  if (f.size() != 3) throw bad("needs three fields LO:HI:N");
  double lo = 0, hi = 0, n = 0;
  if (!parse_double(f[0], &lo) || !std::isfinite(lo)) throw bad("LO \"" + f[0] + "\" is not a finite number");
  if (!parse_double(f[1], &hi) || !std::isfinite(hi)) throw bad("HI \"" + f[1] + "\" is not a finite number");
  if (!parse_double(f[2], &n) || n != std::floor(n)) throw bad("N \"" + f[2] + "\" is not a whole number");
  if (n < 2) throw bad("N = " + f[2] + ": need N >= 2");
  if (n > 1e7) throw bad("N = " + f[2] + ": at most 10000000 values");
  if (!(lo < hi)) throw bad("need LO < HI");
  if (log && !(lo > 0)) throw bad("a log grid needs LO > 0");
  const size_t count = static_cast<size_t>(n);
  std::vector<double> out(count);
  const double a = log ? std::log10(lo) : lo, b = log ? std::log10(hi) : hi;
  const double step = (b - a) / static_cast<double>(count - 1);
  for (size_t i = 0; i < count; ++i) {
    const double x = a + step * static_cast<double>(i);
    out[i] = log ? std::pow(10.0, x) : x;
  }
  out.front() = lo;  // the ends exactly as given
  out.back() = hi;
  return out;
}

int edit_distance(const std::string& a, const std::string& b) {
  std::vector<int> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = static_cast<int>(j);
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = static_cast<int>(i);
    for (size_t j = 1; j <= b.size(); ++j) {
      const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) == std::tolower(static_cast<unsigned char>(b[j - 1]));
      const int sub = prev[j - 1] + (same ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

namespace {
//! The length of the prefix a and b share, ignoring case.
size_t shared_prefix(const std::string& a, const std::string& b) {
  auto low = [](char x) { return std::tolower(static_cast<unsigned char>(x)); };
  size_t p = 0;
  while (p < a.size() && p < b.size() && low(a[p]) == low(b[p])) ++p;
  return p;
}
}  // namespace

std::string closest_match(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  int bestd = 4;
  for (const auto& c : candidates) {
    int d = edit_distance(word, c);
    // A long shared prefix ("resistance" for "resistance_ohm") is a strong hint too.
    const size_t p = shared_prefix(word, c);
    if (p >= 6 && p >= word.size() / 2) d = std::min(d, 2);
    if (d < bestd) {
      bestd = d;
      best = c;
    }
  }
  return best;
}

std::string near_match(const std::string& word, const std::vector<std::string>& candidates) {
  const std::string hint = closest_match(word, candidates);
  if (hint.empty()) return hint;
  const size_t dashes = std::min(word.find_first_not_of('-'), word.size());
  const int allowed = std::max<int>(1, static_cast<int>(word.size() - dashes) / 3);
  const bool prefix = shared_prefix(word, hint) >= dashes + 6;
  return edit_distance(word, hint) <= allowed || prefix ? hint : std::string();
}

std::string format_double(double v) {
  char buf[40];
  return std::string(buf, format_double_to(v, buf));
}

size_t format_double_to(double v, char* buf) {
  if (std::isnan(v)) return std::memcpy(buf, "nan", 3), 3;
  if (std::isinf(v)) return v > 0 ? (std::memcpy(buf, "inf", 3), 3) : (std::memcpy(buf, "-inf", 4), 4);
  // The fewest significant digits that read back equal (std::to_chars' shortest form), at least 6,
  // written as "%.*g" would. Away from powers of two the shortest digits are the correctly rounded
  // ones (the rounding interval is symmetric), so "%.*g" is laid out from them here; one shortest
  // conversion instead of a second, precision-driven one (which cost 3/4 of the time).
  std::uint64_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  const std::uint64_t exponent_bits = (bits >> 52) & 0x7ff, mantissa_bits = bits & ((std::uint64_t{1} << 52) - 1);
  // At a power of two (mantissa 0) the rounding interval is lopsided; subnormals' ulp is too
  // coarse for 6 digits to round like the shortest: both take the round-trip loop below.
  const bool lopsided = mantissa_bits == 0 && exponent_bits != 0;
  const bool subnormal = exponent_bits == 0 && mantissa_bits != 0;
  int prec = 6;
  if (!lopsided && !subnormal) {
    char sci[40];  // [-]d[.ddd]e(+|-)XX[X]
    const auto r = std::to_chars(sci, sci + sizeof sci, v, std::chars_format::scientific);
    const char* d = sci + (sci[0] == '-');
    const char* e = d + 1;
    while (*e != 'e') ++e;
    const char* frac = d + 2;  // the digits after the point (none when e == d + 1)
    const int nfrac = e > d + 1 ? static_cast<int>(e - frac) : 0;
    const int n = 1 + nfrac;  // significant digits
    prec = std::max(6, n);
    int x10 = 0;
    for (const char* c = e + 2; c < r.ptr; ++c) x10 = 10 * x10 + (*c - '0');
    if (e[1] == '-') x10 = -x10;
    char* o = buf;
    if (sci[0] == '-') *o++ = '-';
    if (x10 < -4 || x10 >= prec) {  // %g's scientific style: d.ddd e+XX (the exponent as to_chars wrote it)
      const size_t len = static_cast<size_t>(r.ptr - d);
      std::memcpy(o, d, len);
      return static_cast<size_t>(o + len - buf);
    }
    auto digit = [&](int i) { return i == 0 ? d[0] : frac[i - 1]; };
    if (x10 >= 0) {  // ddd[.ddd]: the digits with the point after x10 + 1 of them
      for (int i = 0; i <= x10; ++i) *o++ = i < n ? digit(i) : '0';
      if (n > x10 + 1) {
        *o++ = '.';
        for (int i = x10 + 1; i < n; ++i) *o++ = digit(i);
      }
    } else {  // 0.000ddd
      *o++ = '0', *o++ = '.';
      for (int i = 0; i < -x10 - 1; ++i) *o++ = '0';
      *o++ = d[0];
      std::memcpy(o, frac, static_cast<size_t>(nfrac));
      o += nfrac;
    }
    return static_cast<size_t>(o - buf);
  }
  // At a power of two the rounding interval is lopsided: the nearest prec-digit decimal (what %g
  // prints) may miss it where the shortest form hits, so check the round trip there.
  for (;; ++prec) {
    const auto w = std::to_chars(buf, buf + 39, v, std::chars_format::general, prec);
    const size_t len = static_cast<size_t>(w.ptr - buf);
    if (prec >= 17) return len;
    double back = 0;
    std::from_chars(buf, w.ptr, back);
    if (back == v) return len;
  }
}

}  // namespace jointdyn::io
