// jointdyn/cli/common.hpp: options every subcommand shares and the helpers that print/write.
#pragma once
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cctype>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "io/config/model_config.hpp"
#include "io/writers/output.hpp"
#include "pipeline/config_overrides.hpp"

namespace jointdyn::cli {

//! Checks with messages a user can act on (CLI11's own print "Value 0 not in range 0.000000 to
//! 1797...[300 digits]" and "File does not exist"): "expected a number > 0, got 0".
extern const CLI::Validator kPositive;     //!< a number > 0
extern const CLI::Validator kNonNegative;  //!< a number >= 0
extern const CLI::Validator kExistingFile;  //!< a file that exists (not a folder)

//! One of the names of an enum option (--format table|json|csv), case-insensitive, with a message
//! that lists them ("expected one of table, json, csv; got 'xml'") where CLI11's CheckedTransformer
//! printed its internal mapping.
template <typename E>
CLI::Validator choice_of(const std::map<std::string, E>& names) {
  std::string list, desc;
  for (const auto& [k, v] : names) {
    (void)v;
    list += (list.empty() ? "" : ", ") + k;
    desc += (desc.empty() ? "" : "|") + k;
  }
  return CLI::Validator(
      [names, list](std::string& s) -> std::string {
        std::string low = s;
        for (char& c : low) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        const auto it = names.find(low);
        if (it == names.end()) return "expected one of " + list + "; got '" + s + "'";
        s = std::to_string(static_cast<int>(it->second));
        return std::string();
      },
      desc);
}

//! A CSV file where a config stands (`jointdyn fit RECORD.csv`, `jointdyn report RECORD.csv`): a
//! record, as --data takes it. Told by its name (.csv, .tsv, .txt) or, for any other name, by a
//! first line with a comma or tab and no YAML "key:".
bool looks_like_record(const std::string& path);

enum class Format { Table, Json, Csv };

struct CommonArgs {
  std::string config;          //!< CONFIG (positional) or --config
  Format format = Format::Table;
  std::string out;             //!< --out FILE: also write the report there (atomically)
  bool print_config = false;   //!< --print-config: show effective settings with origins, exit 0
  std::vector<std::string> set;  //!< --set KEY=VALUE joint overrides (e.g. B=0.001, n=20)
  std::string controller;        //!< --controller p|pd|pid (commands that add_controller_option); "" = the config's
};

//! Adds CONFIG/--config, --format, --out, --print-config and --set to a subcommand.
void add_common_options(CLI::App* sub, CommonArgs* a, const std::string& out_help);

//! Adds --controller p|pd|pid (every joint's controller, before --set applies its gains).
void add_controller_option(CLI::App* sub, CommonArgs* a);

//! Emit a report: to stdout, and to --out when given (written whole or not at all).
void emit(const CommonArgs& a, const std::string& text);

//! A system to analyse: one or more named joints with their transfer functions.
struct System {
  std::string name;
  model::TransferFunction tf;
  std::optional<model::JointParams> joint;  //!< when it came from a joint config
};

//! The digital-loop flags: --rate HZ and --computation-delay (pipeline/config_overrides.hpp applies them).
using pipeline::RateArgs;
void add_rate_options(CLI::App* sub, RateArgs* r);
using pipeline::apply_rate_args;
using pipeline::refuse_shadowed_component;

struct CoefficientArgs {
  std::string num, den;  //!< --num, --den (descending powers of s, or of z with --dt)
  double delay_s = 0.0;  //!< --delay
  double dt_s = 0.0;     //!< --dt: num/den are a discrete G(z) sampled every dt seconds
  RateArgs rate;         //!< --rate / --computation-delay
  bool given() const { return !num.empty() || !den.empty(); }
};
void add_coefficient_options(CLI::App* sub, CoefficientArgs* c);

//! Load the config (if any), apply --set and CLI analysis overrides; returns the config.
//! Exactly one of CONFIG or --num/--den must be given (InputError otherwise).
io::ModelConfig load_with_overrides(const CommonArgs& a);

//! Systems from a config (all joints or the one named) or from --num/--den.
std::vector<System> systems_from(const CommonArgs& a, const CoefficientArgs& c, const std::string& joint,
                                 io::ModelConfig* cfg_out);

using pipeline::parse_band;

//! "0.1 / (4e-06 s^3 + 0.002504 s^2 + 0.0125 s)"
std::string format_tf(const model::TransferFunction& g);
//! Coefficients as a JSON array.
io::Json poly_json(const Poly& p);

//! Help text of a --plot option: "Draw <what> to this SVG (gnuplot) ..." with what happens when
//! it cannot be drawn: the run fails with exit 1 and writes none of its output files (io/render/plot.hpp
//! draws, io/writers/output.hpp's OutputSet commits; JOINTDYN_GNUPLOT names another gnuplot program).
std::string plot_option_help(const std::string& what);

}  // namespace jointdyn::cli

namespace jointdyn::cli {
//! CLI overrides of the config's analysis: section (CLI > YAML > defaults; pipeline applies them).
using pipeline::AnalysisArgs;
void add_analysis_options(CLI::App* sub, AnalysisArgs* a);
using pipeline::apply_analysis_args;
}  // namespace jointdyn::cli
