// tests/input_error_util.hpp: the message of the InputError a call throws, for tests of readers and
// limits that assert on file, line and field.
#pragma once
#include <string>

#include "core/error.hpp"

namespace jointdyn::test {

//! The message of the InputError `f` throws ("" when it throws none; any other exception escapes).
template <typename F>
std::string error_of(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace jointdyn::test
