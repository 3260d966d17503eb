// jointdyn/core/format.hpp: the one printf-style number formatter below io (whose io::format_double
// writes the shortest round-trip text for files): "%.*g" with `significant` digits, for messages of
// model, analysis, identify and design ("nan", "inf", "-inf" as printf writes them).
#pragma once
#include <string>

namespace jointdyn::core {

//! v with `significant` significant digits (1 to 17), as printf's "%.*g" writes it: 0.1, 1.5e-05.
std::string format_g(double v, int significant = 6);

}  // namespace jointdyn::core
