// jointdyn/cli/margins_command.cpp: `jointdyn margins` - exact GM, PM, crossovers, peak gain.
#include <iostream>
#include <memory>

#include "cli/command_registry.hpp"
#include "cli/common.hpp"
#include "cli/report.hpp"
#include "cli/units_option.hpp"
#include "core/display_units.hpp"
#include "io/writers/output.hpp"
#include "io/text/text.hpp"
#include "core/error.hpp"
#include "io/config/arm_config.hpp"
#include "pipeline/arm_margins.hpp"

namespace jointdyn::cli {
namespace {

struct MarginsArgs {
  CommonArgs common;
  CoefficientArgs coeffs;
  AnalysisArgs analysis;
  std::string joint;
  bool check = false;
  std::string units;  //!< --units (table only)
};

// A rigid-body arm config (arm.dh / arm.urdf): the worst margins over the workspace (pipeline/arm_margins.hpp).
int run_arm_margins(const MarginsArgs& a) {
  if (a.coeffs.given()) throw InputError("", "give either CONFIG or --num/--den, not both");
  if (a.coeffs.dt_s > 0.0)
    throw InputError("--dt", "--dt goes with --num/--den (z-domain coefficients); an arm config is sampled with --rate HZ");
  pipeline::ArmMarginsRequest q;
  q.config = a.common.config;
  q.set = a.common.set;
  q.controller = a.common.controller;
  q.analysis = a.analysis;
  q.rate = a.coeffs.rate;
  q.delay_s = a.coeffs.delay_s;
  q.joint = a.joint;
  const units::DisplayUnits shown = units::DisplayUnits::parse(a.units);
  const pipeline::ArmMarginsRun run = pipeline::run_arm_margins(q);
  if (a.common.print_config) {  // the arm's keys and the analysis settings, each with its origin
    std::cout << run.cfg.sources.to_text();
    return 0;
  }
  for (const auto& w : run.cfg.warnings) std::cerr << "warning: " << w << "\n";
  std::string out;
  switch (a.common.format) {
    case Format::Json: out = io::dump_json(pipeline::arm_margins_json(run)) + "\n"; break;
    case Format::Csv: out = io::format_csv(pipeline::arm_margins_rows(run)); break;
    case Format::Table: out = pipeline::arm_margins_text(run, shown); break;
  }
  emit(a.common, out);
  return (a.check && !run.all_met()) ? 1 : 0;
}

int run_margins(const MarginsArgs& a) {
  if (!a.common.config.empty() && io::is_rigid_body_arm_config(a.common.config)) return run_arm_margins(a);
  io::ModelConfig cfg;
  auto systems = systems_from(a.common, a.coeffs, a.joint, &cfg);
  apply_analysis_args(a.analysis, &cfg);
  if (a.coeffs.given()) cfg.analysis.delay_s = a.coeffs.delay_s;
  if (a.common.print_config) {
    std::cout << cfg.sources.to_text();
    return 0;
  }
  const units::DisplayUnits shown = units::DisplayUnits::parse(a.units);
  bool all_pass = true;
  io::Json arr = io::Json::array();
  std::string text;
  std::vector<std::vector<std::string>> rows{
      {"joint", "gm", "gm_db", "wg_rad_s", "pm_deg", "wp_rad_s", "stable", "peak_db", "peak_definition"}};
  for (const auto& s : systems) {
    const auto r = analysis::analyze(s.tf, cfg.analysis.margins, cfg.analysis.peak);
    all_pass = all_pass && analysis::engineering_rule(r, cfg.analysis.min_gm_dB, cfg.analysis.min_pm_deg);
    arr.push_back(loop_json(s, r, cfg.analysis));
    text += loop_text(s, r, cfg.analysis, shown);
    const auto& m = r.margins;
    rows.push_back({s.name, io::format_double(m.gm), io::format_double(m.gm_dB), io::format_double(m.wg_rad_s),
                    io::format_double(m.pm_deg), io::format_double(m.wp_rad_s), m.closed_loop_stable ? "true" : "false",
                    io::format_double(r.peak.value_dB), r.peak.definition});
  }
  std::string out;
  switch (a.common.format) {
    case Format::Json: {
      io::Json j = arr.size() == 1 ? arr[0] : io::Json{{"joints", arr}};
      j["source"] = a.common.config.empty() ? "--num/--den" : a.common.config;
      j["units"] = "SI";  // rad/s, dB, deg as the keys say; --units changes tables, never JSON
      j["warnings"] = cfg.warnings;  // as printed on stderr when the config was loaded
      out = io::dump_json(j) + "\n";
      break;
    }
    case Format::Csv: out = io::format_csv(rows); break;
    case Format::Table:
      out = "jointdyn margins: " + (a.common.config.empty() ? std::string("--num/--den") : a.common.config) + "\n" + text;
      break;
  }
  emit(a.common, out);
  return (a.check && !all_pass) ? 1 : 0;
}

void add_margins_command(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<MarginsArgs>();
  CLI::App* sub = app.add_subcommand("margins", "Exact gain/phase margins, crossovers and peak gain of a joint");
  sub->footer(
      "Exact gain/phase margins, crossover frequencies and peak gain of a joint's loop Kp G (or any G).\n"
      "Crossings come from polynomial roots, never a grid: |N(jw)|^2 = |D(jw)|^2 (gain), Im N conj D = 0 (phase).\n"
      "GM is reported as a ratio and in dB at the phase crossover wg; PM in [-180, 180) deg at the gain\n"
      "crossover wp; the GM closest to 0 dB and the PM with the smallest |PM| are reported, all are listed.\n"
      "A rigid-body arm config (arm.dh / arm.urdf): per joint the worst GM and the worst PM over the workspace\n"
      "(the box of joint limits), each with the pose q where it is worst, beside the nominal pose's margins. A\n"
      "joint's loop depends on q only through its link inertia Jl = M_ii(q) (J = n Jm + Jl / n), so the worst\n"
      "is taken over [min Jl, max Jl] from the workspace search of `jointdyn arm --workspace` (65 inertias, then\n"
      "golden-section refinement), and the pose found by bisection between the lightest and heaviest poses.\n"
      "--set JOINT.KEY=VALUE sets one joint's key (e.g. --set joint2.gear_ratio=80), KEY=VALUE every joint's.\n"
      "No crossing: margin inf, frequency null (JSON) or '-' (table). |G(j0)| = 1 is a touch, not a crossing\n"
      "(1/(s+1): PM inf, as python-control). The loop gain Kp [V/rad] (joint key loop_gain_V_per_rad,\n"
      "default 1 = unity feedback) scales G: GM drops by 20 log10 Kp dB, PM moves to the new crossover.\n"
      "--controller pd|pid: the loop C(s) G(s), C = Kp + Kd s/(Tf s + 1) (+ Ki/s), gains by --set Kd=, Ki=, Tf=\n"
      "(joint keys derivative_gain_V_s_per_rad, integral_gain_V_per_rad_s, derivative_filter_s); with --rate,\n"
      "C(z) by backward Euler, s <- (z - 1)/(z dt), times the ZOH plant.\n"
      "Digital loops: --rate HZ samples the plant through a zero-order hold (exact ZOH), --computation-delay\n"
      "adds one sample of delay; --dt T takes z-domain coefficients. Margins are then exact on |z| = 1 (roots\n"
      "in v = tan(w T/2), not a grid), frequencies in rad/s up to the Nyquist frequency pi/T, as\n"
      "python-control's stability_margins on TransferFunction(num, den, dt).\n"
      "Examples:\n"
      "  jointdyn margins configs/paper_joint1.yaml\n"
      "  jointdyn margins configs/paper_joint1.yaml --set Kp=4        # the loop 4 G: GM 12.04 dB lower\n"
      "  jointdyn margins configs/paper_joint1.yaml --controller pid --set Kp=20 --set Kd=0.2 --set Ki=10 --set Tf=0.002\n"
      "  jointdyn margins configs/paper_joint1.yaml --rate 1000 --computation-delay --format json\n"
      "  jointdyn margins configs/paper_arm.yaml --joint shoulder --format json\n"
      "  jointdyn margins --num \"0.1\" --den \"4e-6 0.002504 0.0125 0\" --delay 0.01\n"
      "  jointdyn margins configs/paper_joint1.yaml --units Hz     # crossovers and bandwidth in Hz\n"
      "  jointdyn margins configs/puma560.yaml                     # per joint the worst GM and PM over the workspace\n"
      "  jointdyn margins configs/puma560.yaml --set joint2.gear_ratio=80 --rate 1000 --format json\n"
      "  jointdyn margins --num \"1\" --den \"1 1 0\" --rate 10        # 1/(s(s+1)) sampled at 10 Hz (ZOH)\n"
      "  jointdyn margins --num \"0.0048374 0.0046788\" --den \"1 -1.9048374 0.9048374\" --dt 0.1");
  add_common_options(sub, &args->common, "Also write the report to this file");
  add_controller_option(sub, &args->common);
  add_coefficient_options(sub, &args->coeffs);
  add_analysis_options(sub, &args->analysis);
  sub->add_option("--joint", args->joint, "Only this joint of an arm config (base, shoulder, elbow; joint2 on configs/puma560.yaml)");
  add_units_option(sub, &args->units);
  sub->add_flag("--check", args->check,
                "Exit 1 unless every joint passes the engineering verdict (stable, GM >= --min-gm, PM >= --min-pm; on a "
                "rigid-body arm at its worst poses)");
  sub->callback([args, exit_code]() { *exit_code = run_margins(*args); });
}

}  // namespace
JOINTDYN_REGISTER_COMMAND(10, add_margins_command);
}  // namespace jointdyn::cli
