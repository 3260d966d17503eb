// jointdyn/io/text/values.hpp: value lists and grids of the command line (sweep --values, bode
// --frequencies) and the allocation-free number formatter the bulk writers use (io/text/text.cpp).
#pragma once
#include <cstddef>
#include <string>
#include <vector>

namespace jointdyn::io {

//! A list of values as parse_coefficients reads one, or a grid: "log:LO:HI:N" (N log-spaced values
//! from LO to HI, both included; 0 < LO < HI) or "lin:LO:HI:N" (N evenly spaced; LO < HI); N >= 2.
//! Throws InputError(where, ...) quoting the text and saying what is wrong with it.
std::vector<double> parse_values(const std::string& text, const std::string& where);
//! True if text is a "log:..." or "lin:..." grid (not a list).
bool is_grid_spec(const std::string& text);

//! format_double (io/text/text.hpp) into buf (at least 40 chars, not terminated); returns the length.
size_t format_double_to(double v, char* buf);

}  // namespace jointdyn::io
