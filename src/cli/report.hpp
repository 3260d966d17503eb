// jointdyn/cli/report.hpp: how a LoopReport is printed (table) and serialised (io/writers/loop_json.hpp; keys are
// documented in README.md, "JSON output").
#pragma once
#include <nlohmann/json.hpp>
#include <string>

#include "analysis/loop_report.hpp"
#include "cli/common.hpp"
#include "core/display_units.hpp"
#include "io/writers/output.hpp"

namespace jointdyn::cli {

io::Json loop_json(const System& s, const analysis::LoopReport& r, const io::AnalysisSettings& a);
//! The margins table of one loop; frequencies in shown's frequency unit (rad/s or Hz), each with
//! its label; dB, deg and the GM ratio as they are.
std::string loop_text(const System& s, const analysis::LoopReport& r, const io::AnalysisSettings& a,
                      const units::DisplayUnits& shown = {});

}  // namespace jointdyn::cli
