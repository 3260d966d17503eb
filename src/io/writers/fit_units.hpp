// jointdyn/io/writers/fit_units.hpp: a fit's table (io::fit_report, ReportFormat::Table) with the channel
// rms and noise in the --units of the run, each figure with its unit label.
#pragma once
#include <string>
#include <vector>

#include "core/display_units.hpp"
#include "identify/fit.hpp"

namespace jointdyn::io {
//! The table text with each channel line of `totals` ("  position   fit 99.9 %  rms ... noise ...")
//! rewritten: rms and noise converted to `shown` and followed by their unit. Other lines unchanged.
std::string with_channel_units(const std::string& table, const std::vector<identify::ChannelFit>& totals,
                               const units::DisplayUnits& shown);
}  // namespace jointdyn::io
