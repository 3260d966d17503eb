// jointdyn/io/text/text.hpp: strict number parsing and small text helpers shared by the readers.
#pragma once
#include <string>
#include <string_view>
#include <vector>

namespace jointdyn::io {

//! Parse a whole token as a double: optional sign, digits, '.', exponent; also "inf", "-inf",
//! "nan" and YAML's ".inf", "-.inf", ".nan" (any case). Surrounding blanks are ignored.
//! Returns false on anything else ("1.2.3", "", "12abc", "0x10").
bool parse_double(std::string_view text, double* out);

//! Split on a delimiter (no quoting); trims blanks around each field.
std::vector<std::string> split(const std::string& s, char delim);
std::string trim(const std::string& s);
//! trim() without the copy: a view into s. Blanks as std::isspace in the "C" locale (the
//! program never sets another): ' ', \t, \n, \v, \f, \r. Inline: the CSV reader calls it per field.
inline std::string_view trim_view(std::string_view s) {
  auto blank = [](char c) { return c == ' ' || (c >= '\t' && c <= '\r'); };
  size_t a = 0, b = s.size();
  while (a < b && blank(s[a])) ++a;
  while (b > a && blank(s[b - 1])) --b;
  return s.substr(a, b - a);
}

//! "0.1 0.002 0" or "0.1, 0.002, 0" or "[0.1, 0.002]": a coefficient list, descending powers.
//! Throws InputError(where, ...) naming the bad token and its position.
std::vector<double> parse_coefficients(const std::string& text, const std::string& where);

//! Levenshtein distance, for "did you mean" hints.
int edit_distance(const std::string& a, const std::string& b);
//! The closest candidate within distance 3 (or sharing a long prefix), "" if none.
std::string closest_match(const std::string& word, const std::vector<std::string>& candidates);
//! closest_match for a typed command or --flag, only when it is a near miss: at most
//! max(1, len/3) edits (len without leading dashes) or a shared prefix of 6+ characters ('xyz' is
//! 3 edits from 'arm' and from '--out' too, which is no hint). Empty otherwise.
std::string near_match(const std::string& word, const std::vector<std::string>& candidates);

//! Shortest round-trip formatting ("%.17g" trimmed to the fewest digits that read back equal).
std::string format_double(double v);

}  // namespace jointdyn::io
