// jointdyn/cli/units_option.hpp: the shared --units option (core/display_units.hpp reads it).
#pragma once
#include <CLI/CLI.hpp>

#include <string>

namespace jointdyn::cli {
//! Adds --units LIST (e.g. "deg,rpm,mA" or "Hz") to a subcommand: the units its tables and plots
//! show (units::DisplayUnits::parse reads it at run time; JSON and CSV stay SI).
void add_units_option(CLI::App* sub, std::string* units);
}  // namespace jointdyn::cli
