// jointdyn/cli/common.hpp: options every subcommand shares and the helpers that print/write.
#pragma once
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cctype>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "io/model_config.hpp"
#include "io/output.hpp"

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

//! The digital-loop flags: --rate HZ and --computation-delay (analysis.sample_rate_hz and
//! analysis.computation_delay_samples).
struct RateArgs {
  double rate_hz = -1.0;          //!< --rate; < 0: not given
  bool computation_delay = false;  //!< --computation-delay
};
void add_rate_options(CLI::App* sub, RateArgs* r);
//! Apply the flags that were given to cfg->analysis (origin "cli (--rate)"); InputError for
//! --computation-delay without a rate.
void apply_rate_args(const RateArgs& r, io::ModelConfig* cfg);
//! Refuses (InputError naming flag) a joint parameter that would change nothing: a component
//! (Jm, Jl, Bm, Bl) of a joint whose config gives the total (J or B) that replaces it.
//! Only the joint named `joint` is checked when it is not empty (design --joint). The message names
//! cfg.path and suggests `example` with each '%' replaced by the total's name (e.g. "--param %").
void refuse_shadowed_component(const std::string& flag, const std::string& name, const io::ModelConfig& cfg,
                               const std::string& joint = "", const std::string& example = "--range %=LO:HI");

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

//! Parse "LO:HI" (rad/s) into the margins band; InputError naming the flag on failure.
void parse_band(const std::string& text, const std::string& flag, analysis::MarginOptions* m);

//! "0.1 / (4e-06 s^3 + 0.002504 s^2 + 0.0125 s)"
std::string format_tf(const model::TransferFunction& g);
//! Coefficients as a JSON array.
io::Json poly_json(const Poly& p);

//! Help text of a --plot option: "Draw <what> to this SVG (gnuplot) ..." with what happens when
//! it cannot be drawn: the run fails with exit 1 and writes none of its output files (io/plot.hpp
//! draws, io/output.hpp's OutputSet commits; JOINTDYN_GNUPLOT names another gnuplot program).
std::string plot_option_help(const std::string& what);

}  // namespace jointdyn::cli

namespace jointdyn::cli {
//! CLI overrides of the config's analysis: section (CLI > YAML > defaults).
struct AnalysisArgs {
  std::string band;        //!< --band LO:HI
  std::string peak;        //!< --peak paper|kv|band
  double peak_w_lo = -1;   //!< --peak-w-lo
  double peak_w_hi = -1;   //!< --peak-w-hi
  double min_gm_dB = -1e300;   //!< --min-gm
  double min_pm_deg = -1e300;  //!< --min-pm
};
void add_analysis_options(CLI::App* sub, AnalysisArgs* a);
//! Apply the flags that were given to cfg->analysis, recording "cli (--flag)" as origin.
void apply_analysis_args(const AnalysisArgs& a, io::ModelConfig* cfg);
}  // namespace jointdyn::cli
