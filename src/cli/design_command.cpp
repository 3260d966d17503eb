// jointdyn/cli/design_command.cpp: `jointdyn design` - NLopt search for the damping and gear
// ratio that maximise an objective (peak gain, crossover, bandwidth) under margin constraints.
#include <cmath>
#include <iostream>
#include <memory>
#include <optional>

#include "cli/command_registry.hpp"
#include "cli/common.hpp"
#include "cli/units_option.hpp"
#include "core/display_units.hpp"
#include "cli/design_outputs.hpp"
#include "cli/design_presentation.hpp"
#include "core/error.hpp"
#include "design/optimize.hpp"
#include "io/config/design_config.hpp"
#include "io/config/fit_result_info.hpp"
#include "io/writers/output.hpp"
#include "io/writers/output_lock.hpp"
#include "io/render/plot.hpp"
#include "io/text/text.hpp"
#include "model/joint_fields.hpp"
#include "pipeline/design_joints.hpp"
#include "pipeline/design_json.hpp"
#include "pipeline/design_map.hpp"
#include "pipeline/design_prep.hpp"
#include "pipeline/figures.hpp"
#include "pipeline/robust_design.hpp"

namespace jointdyn::cli {
namespace {
using io::format_number;

//! The design settings (pipeline::DesignSettingsArgs, bound to the flags) and what only the CLI has.
struct DesignArgs {
  CommonArgs common;  //!< CONFIG, --format, --out, --print-config, --set, --controller (copied into d)
  pipeline::DesignSettingsArgs d;
  std::string plot;
  std::string units;  //!< --units (table only): frequencies in rad/s or Hz
};

int run_design(const DesignArgs& args) {
  pipeline::DesignSettingsArgs d = args.d;
  d.config = args.common.config;
  d.set = args.common.set;
  d.controller = args.common.controller;
  const pipeline::DesignInputs in = pipeline::design_inputs(d);
  const io::ModelConfig& cfg = in.cfg;
  for (const auto& w : cfg.warnings) std::cerr << "warning: " << w << "\n";  // implausible drive keys (issue 22)
  const io::DesignSettings& ds = in.ds;
  if (args.common.print_config) {
    std::cout << cfg.sources.to_text();
    return 0;
  }
  const bool task = !in.drive.task.moves.empty() || !in.drive.task.trajectory.empty();
  if (ds.is_robust() && !args.plot.empty() && !(task && in.workspaces))
    throw InputError("--plot", "the objective map is drawn for a nominal design only (drop --range/--robust; with "
                               "--move on a rigid-body arm the plot shows each joint's speed-torque plane)");
  for (const std::string* o : {&args.common.out, &args.plot})  // before the search, not after it
    if (!o->empty()) io::check_output_path(*o);
  const units::DisplayUnits shown = units::DisplayUnits::parse(args.units);
  const pipeline::DesignOutcome o =
      pipeline::run_design(in, [](const std::string& note) { std::cerr << "design: " << note << "\n"; });
  for (const auto& w : o.warnings) std::cerr << "warning: " << w << "\n";
  std::string text = "jointdyn design: " + in.source + "\n" + o.variables_text + (in.gear ? in.gear->text() : "") +
                     o.search_text;
  if (ds.is_robust())
    for (const auto& r : o.robust) text += robust_text(r, ds, shown, o.ends_of(r.problem.name));
  else
    for (const auto& r : o.run.joints) text += summary_text(r, ds, shown, o.ends_of(r.problem.name));
  text += o.drive_text;
  if (o.certified)  // with a task: the verdict the exit code carries, in words
    text += *o.certified
                ? "certified   yes: the margins hold over the workspace, every joint inside its drive's ratings and "
                  "gear range, the simulated task tracks within " + io::format_number(in.tracking_tolerance_pct, 3) + " %\n"
                : "certified   NO: " + std::to_string(o.drive_errors.size()) + " reason" + (o.drive_errors.size() == 1 ? "" : "s") +
                      " (the design: lines on stderr; JSON warnings)\n";
  const std::string json_text = io::dump_json(o.json) + "\n";
  const Format format = args.common.format;
  std::cout << (format == Format::Json ? json_text : format == Format::Csv ? csv_text(o.run) : text);
  std::cout.flush();
  // --out and --plot are committed together: a failed plot (exit 1) writes neither.
  io::OutputSet outputs;
  const std::string& out = args.common.out;
  if (!out.empty() && o.all_ok) write_design(out, in, o, json_text, &outputs);
  else if (!out.empty()) {
    bool feasible = true;
    for (const auto& r : o.run.joints) feasible = feasible && r.summary.ok();
    std::cerr << "design: " << out << " not written ("
              << (feasible ? "the designs meet their margins, but they are not certified for the task: "
                             "see the drive and tracking lines above; --format json has every joint's design"
                           : "no feasible design for every joint")
              << ")\n";
  }
  if (!args.plot.empty() && o.all_ok) {
    std::string err;
    if (!draw_map(o.run.joints, o, !ds.is_robust(), args.plot, shown, &outputs, &err)) {
      std::cerr << "design: " << err << "\ndesign: no output file written\n";
      return 1;
    }
  }
  outputs.commit();
  return o.all_ok ? 0 : 1;
}

void add_design_command(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<DesignArgs>();
  CLI::App* sub = app.add_subcommand("design", "NLopt design search: damping and gear ratio under margin constraints");
  sub->footer(
      "Search the joint's viscous damping B and gear ratio n (or any listed parameter) for the best objective\n"
      "under gain/phase-margin constraints, with NLopt: a seeded global stage on the log box (GN_ISRES or\n"
      "GN_ORIG_DIRECT_L) then a local refine (LN_COBYLA, or LD_SLSQP with central-difference gradients).\n"
      "Constraints are NLopt inequality constraints, never penalties; margins are exact (polynomial roots).\n"
      "Presets: classic (default): GM >= 6 dB, PM >= 45 deg, closed loop stable. paper: both margins exist and\n"
      "PM in degrees > GM in dB, peak gain >= 20 dB - the paper's rule, which compares degrees with decibels and\n"
      "is not sound practice. Free: exactly the variables named by --vary and the config's design: section\n"
      "(design.vary, design.gear_ratios; a --vary box replaces the section's for that name), every other parameter\n"
      "at its config value; none named: B in [1e-5, 10] N m s/rad. The table's first lines say what is free (its box,\n"
      "from where) and what is fixed (its value, from where); JSON \"free\" and \"fixed\". Default objective\n"
      "peak:<analysis.peak_definition>; a design: section in the config sets all of these (its keys: configs/\n"
      "README.md, \"design:\"; tests/data/design_gear_list.yaml uses every one).\n"
      "Objectives: peak:paper | peak:kv | peak:band (dB), crossover (gain crossover) | bandwidth (closed loop).\n"
      "Exit 0 with a feasible design for every joint; 1 when a box is infeasible (the constraint that cannot be\n"
      "met and the best value reached are named), the solver fails or --plot cannot be drawn; 2 on bad input.\n"
      "--out and --plot are written together or not at all.\n"
      "A rigid-body arm with drive keys and a task (--move, --trajectory): a varied n is searched only inside the ratios\n"
      "its drive can execute the task with (jointdyn arm --gear-range) within the --vary n box (none there: exit 1\n"
      "naming the limits that conflict, with the design at the closest n); the designed n is checked against that\n"
      "range, and the task is simulated at the\n"
      "design with the amplifiers (as arm --simulate): certified (JSON per joint and top-level) only with the margins,\n"
      "n inside its range, no rating exceeded and an end error within --tracking-tolerance % of the move; else exit 1.\n"
      "Examples:\n"
      "  jointdyn design configs/paper_joint1.yaml --preset paper --verify-grid 2000\n"
      "  jointdyn design configs/paper_joint2.yaml --out design2.yaml && jointdyn margins design2.yaml\n"
      "  jointdyn design configs/paper_joint1.yaml --controller pd --set Tf=1e-3 --vary Kp=1:100 --vary Kd=1e-3:1\n"
      "  jointdyn design configs/design_arm.yaml --plot map.svg --format json\n"
      "  jointdyn design configs/paper_arm.yaml --vary B=1e-5:10 --vary n=1:100\n"
      "  jointdyn design configs/puma560_re40.yaml --vary n=1:500 --rate 1000 --move joint2=1:1 --tracking-tolerance 2 --robust workspace --plot drive.svg\n"
      "  jointdyn design configs/paper_joint1.yaml --vary Kp=0.1:100 --objective crossover   # loop gain [V/rad]\n"
      "  jointdyn design configs/paper_joint1.yaml --vary Kp=0.1:100 --objective crossover --rate 1000\n"
      "  jointdyn fit --data datasets/paper_joint1_step.csv --out fit.yaml\n"
      "  jointdyn design --model fit.yaml --set Jm=0.0002 --vary n=5,10,20,50 --objective crossover\n"
      "  jointdyn design configs/design_arm.yaml --robust workspace\n"
      "  jointdyn design configs/puma560_re40.yaml --move joint1=1:1 --move joint2=1:1 --move joint3=1:1 --tracking-tolerance 2 --format json\n"
      "  jointdyn design configs/paper_joint1.yaml --objective crossover --units Hz   # table in Hz\n"
      "  jointdyn design configs/paper_joint1.yaml --vary B=1e-5:10 --range J=0.0005:0.004 --format json\n"
      "Gear ratio on a fit: FIT.yaml knows only J = n Jm + Jl/n at its own n, so --vary n needs the motor inertia\n"
      "(--set Jm=, datasheet; exit 2 without it); Jl = n (J - n Jm) is derived and shown (Bm / Bl likewise with\n"
      "--set Bm=). A fit that did not determine a parameter the design needs is refused (exit 2, names them).\n"
      "Robust (--range, --robust): NLopt constraints on the worst case over a scenario set that grows by the worst\n"
      "points found (scan + golden section per range dimension, ends and interior); certified or exit 1.");
  add_common_options(sub, &args->common,
                     "Write the designed model as a config (DESIGN.yaml, loadable by margins) or, for *.json, the "
                     "JSON report; not written when a joint has no feasible design");
  add_analysis_options(sub, &args->d.analysis);
  add_rate_options(sub, &args->d.rate);
  add_controller_option(sub, &args->common);
  sub->add_option("--model", args->d.model, "Start from a fitted model (FIT.yaml from `jointdyn fit --out`)")
      ->check(kExistingFile);
  sub->add_option("--joint", args->d.joint, "Only this joint of an arm config (base, shoulder, elbow)");
  sub->add_option("--preset", args->d.preset, "Constraint preset: classic (default) or paper");
  sub->add_option("--vary", args->d.vary,
                  "Decision variable NAME=LO:HI (log box) or NAME=V1,V2,... (available values), repeatable; "
                  "NAME [unit]: " + [] {
                    std::string t;  // from the one field table (model/joint_fields.hpp)
                    for (const model::JointField& f : model::joint_fields())
                      t += (t.empty() ? "" : ", ") + std::string(f.name) + " [" + (*f.unit ? f.unit : "-") + "]";
                    return t;
                  }() + ". The named variables (with the config's design.vary) are the free set, the rest stay at their "
                  "config values; replaces the config's bounds for NAME, e.g. --vary n=1:500 --vary Kp=10:1000, --vary n=5,10,20,50");
  sub->add_option("--objective", args->d.objective, "peak:paper, peak:kv, peak:band, crossover or bandwidth");
  sub->add_option("--min-peak", args->d.min_peak_dB, "Constraint: peak gain >= this [dB] (paper preset: 20)");
  sub->add_option("--crossover-band", args->d.crossover_band, "Constraint: gain crossover in LO:HI [rad/s]");
  sub->add_option("--global", args->d.global, "Global stage: isres (default, GN_ISRES), direct (GN_ORIG_DIRECT_L), none");
  sub->add_option("--local", args->d.local, "Local refine: cobyla (default), slsqp, none");
  sub->add_option("--seed", args->d.seed, "Seed for the global stage (default 1)")->check(kNonNegative);
  sub->add_option("--global-evals", args->d.global_evals, "Global budget in model evaluations (0 = 40 d^2)")
      ->check(kNonNegative);
  sub->add_option("--local-evals", args->d.local_evals, "Local budget in model evaluations (0 = 100 d)")
      ->check(kNonNegative);
  sub->add_option("--verify-grid", args->d.verify_grid,
                  "Proof mode: also evaluate an N x N (log) grid over the box and print its best feasible point")
      ->check(kNonNegative);
  add_units_option(sub, &args->units);
  sub->add_option("--range", args->d.ranges,
                  "Robust design: joint parameter NAME=LO:HI [its SI unit] takes every value in the range and every "
                  "constraint must hold at all of them (the objective is the worst too), repeatable; NAME: " +
                      model::joint_field_names_text() + ". e.g. --range Jl=0.05:0.4 (link inertia, kg m^2)");
  sub->add_option("--robust", args->d.robust,
                  "Robust design over workspace (an arm config: each joint over its link-inertia range over every "
                  "configuration) and/or fit:K (--model FIT.yaml: the fit's K-sigma box), e.g. --robust workspace or "
                  "--robust fit:2. The report is a certificate: per constraint its worst value and where, and a dense "
                  "check at --check-points random points beside it");
  sub->add_option("--check-points", args->d.check_points,
                  "Robust design: random points of the independent dense check (default 1000; 0 = none)")
      ->check(kNonNegative);
  sub->add_option("--plot", args->plot,
                  plot_option_help("the objective over the (B, n) box with the feasible boundary and the optimum") +
                      " (*.png: a PNG)");
  sub->add_option("--move", args->d.drive.task.moves,
                  "Rigid-body arm: a task move JOINT=DELTA_RAD:DURATION_S from q = 0 (repeatable; minimum jerk): each "
                  "joint's designed n is checked against the ratios its drive can execute it with (exit 1 outside), "
                  "e.g. --move joint2=1:1");
  sub->add_option("--trajectory", args->d.drive.task.trajectory,
                  "Rigid-body arm: the task as a CSV (time_s, <joint>_position_rad) for the drive check")
      ->check(kExistingFile);
  sub->add_option("--voltage-headroom", args->d.drive.search.voltage_headroom,
                  "With --move/--trajectory: fraction of the supply kept for the loop, in [0, 0.99] (default 0.1)");
  sub->add_option("--feedforward", args->d.drive.feedforward,
                  "With --move/--trajectory: the feed-forward of the simulated task run, none (default), gravity "
                  "(g(q_ref) through each joint's model) or gravity+task (also the reference's speed and "
                  "acceleration), as arm --simulate --feedforward");
  sub->add_option("--tracking-tolerance", args->d.tracking_tolerance_pct,
                  "With --move/--trajectory: the simulated task's end error allowed [% of the move], > 0 (default 1)");
  sub->callback([args, exit_code]() { *exit_code = run_design(*args); });
}

}  // namespace
JOINTDYN_REGISTER_COMMAND(40, add_design_command);
}  // namespace jointdyn::cli
