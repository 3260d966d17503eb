// jointdyn/cli/units_option.cpp
#include "cli/units_option.hpp"

#include "core/display_units.hpp"

namespace jointdyn::cli {
void add_units_option(CLI::App* sub, std::string* units) {
  sub->add_option("--units", *units,
                  "Units of tables and plots, comma-separated, one per quantity: " + units::accepted_units_text() +
                      " (e.g. deg,rpm,mA or Hz); JSON, CSV and the values of other flags (e.g. frequencies in "
                      "rad/s) stay SI");
}
}  // namespace jointdyn::cli
