// jointdyn/io/output.hpp: writing results. Files are written whole or not at all (temp file
// in the same folder, then rename), so a failed run leaves no half-written output.
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace jointdyn::io {

//! JSON with keys in insertion order (what a reader expects to see first comes first).
using Json = nlohmann::ordered_json;

//! Write content to path atomically. Throws InputError(path, ...) if the folder is not writable.
void write_file_atomic(const std::string& path, const std::string& content);

//! JSON number with jointdyn's conventions: +inf -> "inf", -inf -> "-inf", NaN -> null.
Json json_number(double v);

//! A table as aligned text (first row is the header) or CSV.
std::string format_table(const std::vector<std::vector<std::string>>& rows);
std::string format_csv(const std::vector<std::vector<std::string>>& rows);

//! Fixed-point or scientific, whichever reads better, with `sig` significant digits.
std::string format_number(double v, int sig = 4);

}  // namespace jointdyn::io
