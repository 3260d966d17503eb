// jointdyn/core/format.cpp
#include "core/format.hpp"

#include <algorithm>
#include <cstdio>

namespace jointdyn::core {

std::string format_g(double v, int significant) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", std::clamp(significant, 1, 17), v);
  return b;
}

}  // namespace jointdyn::core
