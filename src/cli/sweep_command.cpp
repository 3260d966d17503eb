// jointdyn/cli/sweep_command.cpp: `jointdyn sweep` - the paper's Tables 3 and 4, exactly.
#include <cmath>
#include <iostream>
#include <memory>

#include "cli/command_registry.hpp"
#include "cli/common.hpp"
#include "cli/report.hpp"
#include "core/error.hpp"
#include "cli/units_option.hpp"
#include "core/display_units.hpp"
#include "io/writers/output.hpp"
#include "io/text/text.hpp"
#include "io/text/values.hpp"
#include "model/joint_fields.hpp"

namespace jointdyn::cli {
namespace {

struct SweepArgs {
  CommonArgs common;
  AnalysisArgs analysis;
  RateArgs rate;
  std::string joint;
  std::string param;
  std::string values;
  std::string units;  //!< --units (table only)
};

// For --param n on a joint whose config gives the total J and/or B: what n still moves (the
// back-EMF term n Ke Kt, a J or B given as components) and which totals stay as given; "" when
// neither total is given (n then moves J = n Jm + Jl/n and B = n Bm + Bl/n as well).
std::string gear_note(const model::JointParams& p, const std::string& path) {
  const bool J = !std::isnan(p.total_inertia_kg_m2), B = !std::isnan(p.total_damping_Nms_per_rad);
  if (!J && !B) return "";
  std::vector<std::string> moves;
  if (p.back_emf_convention == model::BackEmfConvention::Physical) moves.push_back("the back-EMF term n Ke Kt");
  if (!J) moves.push_back("J = n Jm + Jl/n");
  if (!B) moves.push_back("B = n Bm + Bl/n");
  std::string moved = moves.empty() ? std::string("nothing in the loop") : "only " + moves[0];
  if (moves.size() > 1) moved += " and " + moves[1];
  const std::string totals = J && B ? "the totals J (inertia_kg_m2) and B (damping_Nms_per_rad), which stay"
                                 : J ? "the total J (inertia_kg_m2), which stays"
                                     : "the total B (damping_Nms_per_rad), which stays";
  const std::string parts = std::string(J ? "motor_inertia_kg_m2 and link_inertia_kg_m2" : "") + (J && B ? ", " : "") +
                            (B ? "motor_damping_Nms_per_rad and link_damping_Nms_per_rad" : "");
  return "joint " + p.name + ": n moves " + moved + ": " + path + " gives " + totals +
         " as given whatever n; give " + parts + " instead for n to move them (J = n Jm + Jl/n, B = n Bm + Bl/n)";
}

// InputError for a param that is no joint parameter, or a component (Jm, Jl, Bm, Bl) of a joint
// whose config gives the total that replaces it (the sweep would print identical rows).
void check_param(const SweepArgs& a, const io::ModelConfig& cfg, const std::string& param) {
  model::JointParams probe;
  if (!io::set_joint_param(&probe, param, 1.0)) {
    const std::string hint = io::closest_joint_param(param);
    throw InputError("--param " + param, "not a joint parameter" +
                                             (hint.empty() ? std::string() : " (did you mean '" + hint + "'?)") +
                                             "; use one of " + model::joint_field_names_text() + " or a YAML key");
  }
  refuse_shadowed_component(a.param.empty() ? a.common.config + ": sweep.param" : "--param " + param, param, cfg,
                            a.joint, "--param %");
  const model::JointField* f = model::find_joint_field(param);
  for (const model::JointParams& p : cfg.joints)
    if ((a.joint.empty() || p.name == a.joint) && !model::field_applies(p, *f))
      throw InputError("--param " + param, "'" + param + "' is a gain joint " + p.name + "'s controller (" +
                                               model::to_string(p.controller) + ") does not have: the sweep would "
                                               "print identical rows; add --controller pid");
}

// The swept parameter and its values: the config's sweep: section, then --param and --values over
// it (recorded in cfg->sources); InputError when there is nothing to sweep or the parameter is bad.
void sweep_setting(const SweepArgs& a, io::ModelConfig* c, std::string* param, std::vector<double>* values) {
  io::ModelConfig& cfg = *c;
  *param = cfg.sweep ? cfg.sweep->param : "B";
  *values = cfg.sweep ? cfg.sweep->values : std::vector<double>{};
  if (!a.param.empty()) {
    *param = a.param;
    cfg.sources.set("sweep.param", *param, "cli (--param)");
  }
  if (!a.values.empty()) {
    *values = io::parse_values(a.values, "--values");
    cfg.sources.set("sweep.values", io::is_grid_spec(a.values) ? a.values : "[" + a.values + "]", "cli (--values)");
  }
  if (values->empty())
    throw InputError(a.common.config, "nothing to sweep: give --values (e.g. --values 10,0.1,0.01) or a "
                                      "'sweep:' section with 'values:'");
  check_param(a, cfg, *param);
}

// The table's lines under one joint's rows: the peak definition, the two rules, the band, the note.
std::string table_footer(const io::ModelConfig& cfg, const std::string& peak_desc, const std::string& note) {
  std::string out = "peak gain: " + peak_desc + "\n" +
                    "paper rule: peak gain >> 0 (> 20 dB), GM and PM both exist, PM [deg] > GM [dB]  (the paper's "
                    "rule; it compares degrees with decibels)\n"
                    "'-': no crossing (infinite margin)\n"
                    "engineering: closed loop stable, GM >= " + io::format_number(cfg.analysis.min_gm_dB, 3) +
                    " dB, PM >= " + io::format_number(cfg.analysis.min_pm_deg, 3) + " deg\n";
  if (cfg.analysis.margins.band_lo_rad_s > 0 || std::isfinite(cfg.analysis.margins.band_hi_rad_s))
    out += "band: crossings outside [" + io::format_number(cfg.analysis.margins.band_lo_rad_s, 3) + ", " +
           io::format_number(cfg.analysis.margins.band_hi_rad_s, 3) + "] rad/s are not reported ('-')\n";
  if (!note.empty()) out += "note: " + note + "\n";
  return out + "\n";
}

// One CSV row (joint, value, gm, gm_db, pm_deg, peak_db, wg_rad_s, wp_rad_s, stable, paper_rule,
// engineering), written number by number.
void append_csv_row(const std::string& joint, double v, const analysis::LoopReport& r, bool paper, bool eng,
                    std::string* out) {
  const auto& m = r.margins;
  char buf[40];
  auto num = [&](double x) {
    out->append(buf, io::format_double_to(x, buf));
    *out += ',';
  };
  *out += joint;
  *out += ',';
  for (double x : {v, m.gm, m.gm_dB, m.pm_deg, r.peak.value_dB, m.wg_rad_s, m.wp_rad_s}) num(x);
  *out += m.closed_loop_stable ? "true," : "false,";
  *out += paper ? "true," : "false,";
  *out += eng ? "true\n" : "false\n";
}

// One table row: the value, the margins ('-' for none), the peak, the crossovers in shown's unit, the verdicts.
std::vector<std::string> table_row(double v, const analysis::LoopReport& r, bool paper, bool eng,
                                   const units::DisplayUnits& shown) {
  const auto& m = r.margins;
  auto margin = [](double x) { return std::isinf(x) ? std::string("-") : io::format_number(x, 4); };
  const auto hz = units::Quantity::Frequency;
  return {io::format_number(v, 4), margin(m.gm_dB), margin(m.pm_deg), io::format_number(r.peak.value_dB, 4),
          io::format_number(shown.show(hz, m.wg_rad_s), 4), io::format_number(shown.show(hz, m.wp_rad_s), 4),
          m.closed_loop_stable ? "yes" : "NO", paper ? "pass" : "fail", eng ? "pass" : "fail"};
}

int run_sweep(const SweepArgs& a) {
  if (a.common.config.empty()) throw InputError("", "sweep needs a CONFIG (e.g. configs/paper_joint1.yaml)");
  io::ModelConfig cfg = load_with_overrides(a.common);
  apply_analysis_args(a.analysis, &cfg);
  apply_rate_args(a.rate, &cfg);
  std::string param;
  std::vector<double> values;
  sweep_setting(a, &cfg, &param, &values);
  if (a.common.print_config) {
    std::cout << cfg.sources.to_text();
    return 0;
  }
  std::vector<size_t> idx;
  if (!a.joint.empty()) idx.push_back(cfg.joint_index(a.joint));
  else
    for (size_t j = 0; j < cfg.joints.size(); ++j) idx.push_back(j);
  const units::DisplayUnits shown = units::DisplayUnits::parse(a.units);

  // Each format is written directly: the CSV and the table never build JSON, the JSON never
  // formats table text; every row costs the same whatever the row count.
  std::string out;
  io::Json joints = io::Json::array();
  std::vector<std::string> warnings;  // JSON "warnings" (always there), table lines, stderr for CSV
  const model::JointField* swept = model::find_joint_field(param);  // not null: check_param passed
  if (a.common.format == Format::Csv) {
    out.reserve(64 + values.size() * idx.size() * 160);
    // The swept column names its unit like the others (B_Nms_per_rad, J_kg_m2; n has none).
    out += "joint," + model::column_name(*swept) +
           ",gm,gm_db,pm_deg,peak_db,wg_rad_s,wp_rad_s,stable,paper_rule,engineering\n";
  }
  for (size_t j : idx) {
    const std::string frequency = shown.label(units::Quantity::Frequency);
    const std::string param_head = param + (*swept->unit ? std::string(" [") + swept->unit + "]" : "");
    std::vector<std::vector<std::string>> rows;
    if (a.common.format == Format::Table) {
      rows.reserve(values.size() + 1);
      rows.push_back({param_head, "GM dB", "PM deg", "peak dB", "wg " + frequency, "wp " + frequency, "stable",
                      "paper rule", "engineering"});
    }
    io::Json jrows = io::Json::array();
    std::string peak_desc;
    const std::string note =
        swept && swept->member == &model::JointParams::gear_ratio ? gear_note(cfg.joints[j], a.common.config) : "";
    if (!note.empty()) warnings.push_back(note);
    for (double v : values) {
      model::JointParams p = cfg.joints[j];
      io::set_joint_param(&p, param, v);
      const auto issues = model::validate(p);
      if (!issues.empty())
        throw InputError("--values", param + " = " + io::format_double(v) + " makes '" + issues.front().field +
                                         "' = " + io::format_double(issues.front().value) + ", which should be " +
                                         issues.front().expected);
      // CSV and table print the margins, the peak and the verdicts only: the closed-loop figures
      // (resonant peak, bandwidth: half the per-row cost) are computed for JSON alone. The printed
      // figures are the same bits either way (tests/analysis_loop_report_test.cpp, cli_sweep_fast_test).
      analysis::LoopParts parts;
      parts.closed_loop = a.common.format == Format::Json;
      const model::TransferFunction tf = analysis::open_loop({p, cfg.analysis});
      const auto r = analysis::analyze(tf, cfg.analysis.margins, cfg.analysis.peak, parts);
      const bool paper = analysis::paper_rule(r);
      const bool eng = analysis::engineering_rule(r, cfg.analysis.min_gm_dB, cfg.analysis.min_pm_deg);
      switch (a.common.format) {
        case Format::Csv:
          append_csv_row(p.name, v, r, paper, eng, &out);
          break;
        case Format::Table:
          peak_desc = r.peak.description;
          rows.push_back(table_row(v, r, paper, eng, shown));
          break;
        case Format::Json: {
          io::Json row = loop_json(System{p.name, tf, p}, r, cfg.analysis);
          row[param] = v;
          row["paper_rule"] = paper;
          row["engineering"] = eng;
          jrows.push_back(std::move(row));
          break;
        }
      }
    }
    if (a.common.format == Format::Table) {
      out += "joint " + cfg.joints[j].name + ": sweep of " + param + " (" + a.common.config + ")\n";
      out += io::format_table(rows);
      out += table_footer(cfg, peak_desc, note);
    }
    if (a.common.format == Format::Json)
      joints.push_back({{"name", cfg.joints[j].name}, {"rows", std::move(jrows)}});
  }
  if (a.common.format == Format::Json) {
    io::Json jout = {{"source", a.common.config}, {"param", param}, {"units", "SI"},
                     {"peak_definition", analysis::to_string(cfg.analysis.peak.definition)}};
    if (joints.size() == 1) jout["rows"] = joints[0]["rows"];
    jout["joints"] = std::move(joints);
    jout["warnings"] = warnings;
    out = io::dump_json(jout) + "\n";
  }
  if (a.common.format == Format::Csv)
    for (const auto& w : warnings) std::cerr << "warning: " << w << "\n";
  emit(a.common, out);
  return 0;
}

void add_sweep_command(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<SweepArgs>();
  CLI::App* sub = app.add_subcommand("sweep", "Sweep one joint parameter; prints the paper's Tables 3 and 4");
  sub->footer(
      "Sweep one joint parameter and tabulate GM, PM, peak gain, crossovers and two verdicts:\n"
      "the paper's rule (peak gain >> 0, both margins exist, PM deg > GM dB) and an engineering one\n"
      "(stable, GM >= 6 dB, PM >= 45 deg by default).\n"
      "CSV columns: joint, the swept parameter named with its SI unit (B_Nms_per_rad, J_kg_m2,\n"
      "Kp_V_per_rad; n has none), gm, gm_db, pm_deg, peak_db, wg_rad_s, wp_rad_s, stable, paper_rule, engineering.\n"
      "Examples:\n"
      "  jointdyn sweep configs/paper_joint1.yaml                      # Table 3 (values from the config)\n"
      "  jointdyn sweep configs/paper_joint2.yaml --param B --values 10,0.1,0.01,0.001,1e-5   # Table 4\n"
      "  jointdyn sweep configs/paper_joint1.yaml --band 1e-2:1e5      # as read off the paper's plots\n"
      "  jointdyn sweep configs/paper_joint1.yaml --controller pd --set Kp=20 --param Kd --values 0.01,0.1,1\n"
      "  jointdyn sweep configs/paper_joint1.yaml --values log:1e-5:10:10000 --format csv > sweep.csv\n"
      "  jointdyn sweep configs/paper_joint1.yaml --values lin:0.001:0.01:10 --units Hz   # crossovers in Hz\n"
      "  jointdyn sweep configs/paper_joint1.yaml --param Kp --values 0.5,1,2,4   # loop gain Kp [V/rad]\n"
      "  jointdyn sweep configs/paper_joint1.yaml --rate 1000 --computation-delay   # a 1 kHz digital loop");
  add_common_options(sub, &args->common, "Also write the table to this file");
  add_controller_option(sub, &args->common);
  add_analysis_options(sub, &args->analysis);
  add_rate_options(sub, &args->rate);
  sub->add_option("--param", args->param,
                  "Parameter to sweep: B (default) or another of " + model::joint_field_names_text() +
                      " (or a YAML key). A component (Jm, Jl, Bm, Bl) is refused when the config gives the total J "
                      "or B; then n moves only the back-EMF term n Ke Kt (a note says so; JSON warnings), e.g. "
                      "--param n --values 1,10,100");
  sub->add_option("--values", args->values,
                  "Comma-separated values (e.g. 10,0.1,0.01,0.001,1e-5) or a grid: log:LO:HI:N (N log-spaced, "
                  "0 < LO < HI) or lin:LO:HI:N (N evenly spaced), ends included, N >= 2");
  add_units_option(sub, &args->units);
  sub->add_option("--joint", args->joint, "Only this joint of an arm config");
  sub->callback([args, exit_code]() { *exit_code = run_sweep(*args); });
}

}  // namespace
JOINTDYN_REGISTER_COMMAND(30, add_sweep_command);
}  // namespace jointdyn::cli
