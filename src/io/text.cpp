// jointdyn/io/text.cpp
#include "io/text.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "core/error.hpp"

namespace jointdyn::io {

std::string trim(const std::string& s) {
  size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return s.substr(a, b - a);
}

std::vector<std::string> split(const std::string& s, char delim) {
  std::vector<std::string> out;
  size_t start = 0;
  for (size_t i = 0; i <= s.size(); ++i) {
    if (i == s.size() || s[i] == delim) {
      out.push_back(trim(s.substr(start, i - start)));
      start = i + 1;
    }
  }
  return out;
}

bool parse_double(const std::string& text, double* out) {
  std::string t = trim(text);
  if (t.empty() || t.size() > 64) return false;
  std::string low;
  for (char c : t) low += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const double inf = std::numeric_limits<double>::infinity();
  if (low == "inf" || low == "+inf" || low == ".inf" || low == "+.inf" || low == "infinity") return *out = inf, true;
  if (low == "-inf" || low == "-.inf" || low == "-infinity") return *out = -inf, true;
  if (low == "nan" || low == ".nan") return *out = std::numeric_limits<double>::quiet_NaN(), true;
  // Grammar check first: strtod alone would accept hex floats and "infinity" spellings.
  size_t i = 0;
  if (t[i] == '+' || t[i] == '-') ++i;
  size_t digits = 0;
  while (i < t.size() && std::isdigit(static_cast<unsigned char>(t[i]))) ++i, ++digits;
  if (i < t.size() && t[i] == '.') {
    ++i;
    while (i < t.size() && std::isdigit(static_cast<unsigned char>(t[i]))) ++i, ++digits;
  }
  if (digits == 0) return false;
  if (i < t.size() && (t[i] == 'e' || t[i] == 'E')) {
    ++i;
    if (i < t.size() && (t[i] == '+' || t[i] == '-')) ++i;
    size_t ed = 0;
    while (i < t.size() && std::isdigit(static_cast<unsigned char>(t[i]))) ++i, ++ed;
    if (ed == 0) return false;
  }
  if (i != t.size()) return false;
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(t.c_str(), &end);
  if (end != t.c_str() + t.size()) return false;
  *out = v;  // overflow gives +-inf, which validation then rejects by name
  return true;
}

std::vector<double> parse_coefficients(const std::string& text, const std::string& where) {
  std::string t = trim(text);
  if (!t.empty() && t.front() == '[') {
    if (t.back() != ']') throw InputError(where, "coefficient list \"" + text + "\" opens '[' but does not close it");
    t = t.substr(1, t.size() - 2);
  }
  for (char& c : t)
    if (c == ',' || c == ';' || c == '\t') c = ' ';
  std::vector<double> out;
  size_t i = 0;
  int index = 0;
  while (i < t.size()) {
    while (i < t.size() && t[i] == ' ') ++i;
    if (i >= t.size()) break;
    size_t j = i;
    while (j < t.size() && t[j] != ' ') ++j;
    const std::string tok = t.substr(i, j - i);
    double v;
    if (!parse_double(tok, &v) || !std::isfinite(v))
      throw InputError(where, "coefficient " + std::to_string(index + 1) + " \"" + tok +
                                  "\" is not a finite number (expected e.g. \"4e-6 0.002504 0.0125 0\")");
    out.push_back(v);
    ++index;
    i = j;
  }
  if (out.empty()) throw InputError(where, "empty coefficient list (expected numbers in descending powers of s)");
  return out;
}

int edit_distance(const std::string& a, const std::string& b) {
  std::vector<int> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = static_cast<int>(j);
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = static_cast<int>(i);
    for (size_t j = 1; j <= b.size(); ++j) {
      const int sub = prev[j - 1] + (std::tolower(a[i - 1]) == std::tolower(b[j - 1]) ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string closest_match(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  int bestd = 4;
  for (const auto& c : candidates) {
    int d = edit_distance(word, c);
    // A long shared prefix ("resistance" for "resistance_ohm") is a strong hint too.
    size_t p = 0;
    while (p < word.size() && p < c.size() && std::tolower(word[p]) == std::tolower(c[p])) ++p;
    if (p >= 6 && p >= word.size() / 2) d = std::min(d, 2);
    if (d < bestd) {
      bestd = d;
      best = c;
    }
  }
  return best;
}

std::string format_double(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[40];
  for (int prec = 6; prec <= 17; ++prec) {
    std::snprintf(buf, sizeof buf, "%.*g", prec, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

}  // namespace jointdyn::io
