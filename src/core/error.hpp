// jointdyn/core/error.hpp: the error for bad user input (the second of Ceres's three tiers).
// API misuse is an assert; numerical outcomes are statuses in a Summary; bad input throws this.
#pragma once
#include <stdexcept>
#include <string>

namespace jointdyn {

//! Bad user input. what() reads like a compiler diagnostic:
//!   "configs/motor.yaml:7:3: resistance_ohm = -0.5 should be > 0"
//! where() is "file:line[:col]" (may be empty when no location applies).
class InputError : public std::runtime_error {
 public:
  InputError(std::string where, const std::string& message)
      : std::runtime_error(where.empty() ? message : where + ": " + message),
        where_(std::move(where)),
        message_(message) {}
  const std::string& where() const { return where_; }
  const std::string& message() const { return message_; }

 private:
  std::string where_;
  std::string message_;
};

//! "file:line" or "file:line:col" (1-based line and column; col <= 0 omitted).
inline std::string location(const std::string& file, int line, int col = 0) {
  std::string s = file;
  if (line > 0) s += ":" + std::to_string(line);
  if (line > 0 && col > 0) s += ":" + std::to_string(col);
  return s;
}

}  // namespace jointdyn
