// jointdyn/io/writers/loop_json.hpp: a LoopReport as JSON, the keys of `jointdyn margins --format json`
// (documented in README.md, "JSON output"). Shared by the CLI (margins, sweep) and the Python
// module, so both return the same keys and values.
#pragma once
#include <string>

#include "analysis/loop_report.hpp"
#include "io/config/model_config.hpp"
#include "io/writers/output.hpp"
#include "model/transfer_function.hpp"

namespace jointdyn::io {

//! name: the joint (or "G" for given coefficients); from_joint: the plant came from a joint
//! config, so transfer_function.output names the settings' output ("given" otherwise).
Json loop_json(const std::string& name, const model::TransferFunction& tf, bool from_joint,
               const analysis::LoopReport& r, const AnalysisSettings& a);

}  // namespace jointdyn::io
