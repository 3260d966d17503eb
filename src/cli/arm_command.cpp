// jointdyn/cli/arm_command.cpp: `jointdyn arm` - the rigid-body dynamics of an arm (URDF or DH,
// Orocos KDL) at one state, or its workspace table: the inertia range each joint must tolerate,
// or (--simulate) the coupled arm under its position loops beside the independent-joint prediction.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>

#include "cli/command_registry.hpp"
#include "cli/common.hpp"
#include "cli/units_option.hpp"
#include "core/display_units.hpp"
#include "core/error.hpp"
#include "io/config/arm_config.hpp"
#include "io/writers/output.hpp"
#include "io/render/gnuplot_chart.hpp"
#include "io/render/plot.hpp"
#include "io/text/text.hpp"
#include "pipeline/figures.hpp"
#include "pipeline/arm.hpp"
#include "pipeline/arm_held.hpp"
#include "pipeline/arm_json.hpp"
#include "pipeline/arm_simulation.hpp"
#include "pipeline/drive_design.hpp"
#include "model/joint_fields.hpp"

namespace jointdyn::cli {
namespace {

struct ArmArgs {
  std::string config;
  Format format = Format::Table;
  std::string out;
  bool print_config = false;
  std::vector<double> q, qd, qdd;  //!< --q, --qd, --qdd
  bool workspace = false;          //!< --workspace
  int grid = 73;                   //!< --grid
  bool grid_given = false;
  long evaluations = analysis::WorkspaceOptions{}.evaluations;  //!< --evaluations
  bool evaluations_given = false;
  double budget_s = pipeline::WorkspaceRequest{}.budget_s;     //!< --budget
  bool budget_given = false;
  std::string plot;                //!< --plot FILE.svg (workspace maps, or the simulation)
  bool simulate = false;           //!< --simulate
  pipeline::ArmSimulateRequest sim;  //!< --step, --duration, --gravity, --sample-rate, --dt, --loop-gain, --controller, --feedforward
  std::string gravity = "on";      //!< --gravity on|off
  std::vector<std::string> sim_flags_given;  //!< simulation flags seen (refused without --simulate)
  std::string units;               //!< --units (with --simulate: speeds and currents of the tables)
  bool gear_range = false;         //!< --gear-range: the gear ratios each drive can execute the task with
  double voltage_headroom = 0.1;   //!< --voltage-headroom (with --gear-range)
  std::string holding = "workspace";  //!< --holding workspace|task (with --gear-range)
  std::vector<std::string> gear_flags_given;  //!< --voltage-headroom / --holding seen
  std::vector<std::string> set;    //!< --set KEY=VALUE / JOINT.KEY=VALUE on the motors (every mode)
};

// Flags of the simulation that also shape a --gear-range task.
bool task_flag(const std::string& name) {
  return name == "--move" || name == "--profile" || name == "--trajectory" || name == "--gravity" || name == "--units";
}

// --units for the simulation's tables: speeds and currents; angles, times and frequencies stay SI there.
units::DisplayUnits simulation_units(const std::string& text) {
  const units::DisplayUnits u = units::DisplayUnits::parse(text);
  for (const units::Quantity q : {units::Quantity::Angle, units::Quantity::Frequency, units::Quantity::Time})
    if (u.of(q).per_si != 1.0)
      throw InputError("--units " + text, std::string("arm --simulate and --gear-range show speeds (rpm, deg/s) and currents (mA) in other "
                                                      "units; their angles, times and frequencies stay SI (drop '") +
                                              u.label(q) + "')");
  return u;
}

void check_combination(const ArmArgs& a) {
  if (a.format == Format::Csv) throw InputError("--format", "arm writes table or json");
  if (!a.gear_range && !a.gear_flags_given.empty()) throw InputError(a.gear_flags_given.front(), "belongs to --gear-range");
  if (a.gear_range) {
    if (a.simulate || a.workspace) throw InputError("--gear-range", "give it without --simulate/--workspace");
    for (const auto& f : a.sim_flags_given)
      if (!task_flag(f)) throw InputError(f, "belongs to --simulate (--gear-range takes --q, --move, --profile, --trajectory, --gravity, --units)");
    if (!a.qd.empty() || !a.qdd.empty()) throw InputError(a.qd.empty() ? "--qdd" : "--qd", "the task starts at rest from --q");
    if (a.grid_given || !a.plot.empty()) throw InputError(a.grid_given ? "--grid" : "--plot", "belongs to --workspace or --simulate");
    return;
  }
  if (!a.simulate && !a.sim_flags_given.empty())
    throw InputError(a.sim_flags_given.front(), "belongs to --simulate");
  if (a.simulate && a.workspace) throw InputError("--simulate", "give either --simulate or --workspace");
  if (a.simulate && (!a.qd.empty() || !a.qdd.empty()))
    throw InputError(a.qd.empty() ? "--qdd" : "--qd", "the simulation starts at rest from --q: give it without --qd/--qdd");
  if (a.simulate && a.grid_given) throw InputError("--grid", "belongs to --workspace");
  if (a.simulate && (a.evaluations_given || a.budget_given))
    throw InputError(a.evaluations_given ? "--evaluations" : "--budget", "belongs to --workspace");
  if (a.simulate) return;
  if (a.workspace && (!a.q.empty() || !a.qd.empty() || !a.qdd.empty()))
    throw InputError("--workspace", "searches over the joint limits: give it without --q/--qd/--qdd");
  if (!a.workspace && (a.grid_given || a.evaluations_given || a.budget_given || !a.plot.empty()))
    throw InputError(a.grid_given          ? "--grid"
                     : a.evaluations_given ? "--evaluations"
                     : a.budget_given      ? "--budget"
                                           : "--plot",
                     "belongs to --workspace");
  if (a.grid_given && a.evaluations_given)
    throw InputError("--grid", "give either --grid N (a full grid) or --evaluations N (the search's budget)");
  if (!a.workspace && a.q.empty() && !a.print_config)
    throw InputError("arm", "give --q Q1,Q2,... (dynamics at a state), --workspace, --simulate or --gear-range (see jointdyn arm --help)");
}


int run_state(const ArmArgs& a, const io::ArmConfig& cfg) {
  const auto s = pipeline::arm_state(cfg, a.q, a.qd, a.qdd);
  for (const auto& w : pipeline::out_of_range(cfg, s.q)) std::cerr << "warning: " << w << "\n";
  const std::string text = a.format == Format::Json
                               ? io::dump_json(pipeline::state_json_with_held(cfg, s)) + "\n"
                               : pipeline::held_text(cfg, pipeline::held_joints(cfg, s.q, s.qd, s.qdd)) +
                                     pipeline::arm_state_text(cfg, s);
  io::OutputSet outputs;
  if (!a.out.empty()) outputs.stage(a.out, text);
  outputs.commit();
  std::cout << text;
  return 0;
}

int run_workspace(const ArmArgs& a, const io::ArmConfig& cfg) {
  pipeline::WorkspaceRequest req;
  req.options.grid = a.grid;
  req.options.evaluations = a.evaluations;
  if (a.grid_given) req.options.method = analysis::WorkspaceMethod::Grid, req.flag = "--grid";
  if (a.evaluations_given) req.options.method = analysis::WorkspaceMethod::Search, req.flag = "--evaluations";
  req.budget_s = a.budget_s;
  std::string err;  // the plot's
  const pipeline::WorkspaceRun run = pipeline::run_workspace(cfg, req);
  auto held = pipeline::held_joints(cfg, pipeline::motorised_pose(cfg));
  pipeline::add_workspace_gravity(cfg, run.options, &held);
  const std::string text = a.format == Format::Json ? io::dump_json(pipeline::workspace_json_with_held(cfg, run)) + "\n"
                                                    : pipeline::held_text(cfg, held) + pipeline::workspace_text(cfg, run);
  io::OutputSet outputs;
  if (!a.out.empty()) outputs.stage(a.out, text);
  if (!a.plot.empty()) {
    const pipeline::Figure f = pipeline::workspace_inertia_figure(cfg, std::min(a.grid, 121));
    if (f.panels.empty()) err = "no joint's link inertia changes over the workspace: nothing to map";
    if (f.panels.empty() || !io::draw_plot(io::gnuplot_job(f.panels, f.title), a.plot, &outputs, &err)) {
      std::cout << text;
      std::cerr << "error: " << err << "\narm: no output file written\n";
      return 1;
    }
  }
  outputs.commit();
  std::cout << text;
  if (a.format != Format::Json && !a.plot.empty()) std::cout << "wrote " << a.plot << "\n";
  return 0;
}

int run_simulate(const ArmArgs& a, const io::ArmConfig& cfg) {
  pipeline::ArmSimulateRequest req = a.sim;
  req.q0_rad = a.q;
  req.gravity = a.gravity == "on";
  const units::DisplayUnits shown = simulation_units(a.units);
  const pipeline::ArmSimulateResult r = pipeline::simulate_arm(cfg, req);
  for (const auto& w : r.warnings) std::cerr << "warning: " << w << "\n";  // the config's and --q's too
  const std::string text = a.format == Format::Json ? io::dump_json(pipeline::simulation_json_with_held(cfg, r)) + "\n"
                                                    : pipeline::held_text(cfg, r.held) + pipeline::arm_simulation_text(r, shown);
  if (!r.ok()) {
    std::cout << text;
    std::cerr << "error: the coupled simulation stopped at t = " << r.coupled.t_s.back() << " s: " << r.message
              << "\narm: no output file written\n";
    return 1;
  }
  io::OutputSet outputs;  // the CSV and the plot together or not at all
  if (!a.out.empty()) outputs.stage(a.out, pipeline::arm_simulation_csv(r));
  std::string err;
  // A task on an arm with drive data: positions, speed-torque planes and currents; else the step plot.
  const std::vector<io::LineChart> task_charts =
      req.moves.empty() && req.trajectory.empty() ? std::vector<io::LineChart>{} : pipeline::arm_task_charts(r, shown);
  const bool png = a.plot.size() >= 4 && a.plot.substr(a.plot.size() - 4) == ".png";
  const pipeline::Figure fig =
      task_charts.empty() ? pipeline::arm_step_figure(r)
                          : pipeline::Figure{"jointdyn arm --simulate: the task and each drive",
                                             std::vector<io::ChartPanel>(task_charts.begin(), task_charts.end())};
  const io::PlotJob job = io::gnuplot_job(fig.panels, fig.title, png);
  if (!a.plot.empty() && !io::draw_plot(job, a.plot, &outputs, &err)) {
    std::cout << text;
    std::cerr << "error: " << err << "\narm: no output file written\n";
    return 1;
  }
  const std::vector<std::string> written = outputs.paths();
  outputs.commit();
  std::cout << text;
  if (a.format != Format::Json)
    for (const auto& p : written) std::cout << "wrote " << p << "\n";
  return 0;
}

int run_gear_range(const ArmArgs& a, const io::ArmConfig& cfg) {
  pipeline::refuse_held_specs(cfg, a.sim.moves, "--move");
  pipeline::DriveDesignRequest req;
  req.task.moves = a.sim.moves;
  req.task.profile = a.sim.profile;
  req.task.trajectory = a.sim.trajectory;
  req.task.q0_rad = a.q;
  req.gravity = a.gravity == "on";
  req.holding = a.holding;
  req.search.voltage_headroom = a.voltage_headroom;
  const pipeline::DriveDesignResult r = pipeline::drive_gear_intervals(cfg, req);
  for (const auto& w : r.warnings) std::cerr << "warning: " << w << "\n";
  const units::DisplayUnits shown = simulation_units(a.units);
  const std::string text =
      a.format == Format::Json
          ? io::dump_json(pipeline::gear_range_json_with_held(cfg, r, a.q)) + "\n"
          : pipeline::held_text(cfg, pipeline::held_joints(cfg, pipeline::motorised_pose(cfg, a.q))) +
                pipeline::drive_design_text(r, shown);
  io::OutputSet outputs;
  if (!a.out.empty()) outputs.stage(a.out, text);
  outputs.commit();
  std::cout << text;
  if (r.feasible()) return 0;
  for (const auto& j : r.joints)
    if (!j.interval.feasible) std::cerr << "error: joint " << j.name << ": " << j.interval.message << "\n";
  return 1;
}

// --print-config: the run's settings beside the config's keys, each with its source (cli or default).
void add_run_sources(const ArmArgs& a, io::ConfigSources* src) {
  const auto given = [&](const std::string& flag) {
    for (const auto* v : {&a.sim_flags_given, &a.gear_flags_given})
      if (std::find(v->begin(), v->end(), flag) != v->end()) return true;
    return false;
  };
  const auto from = [&](const std::string& flag) { return given(flag) ? "cli (" + flag + ")" : std::string("default"); };
  const auto list = [](const std::vector<std::string>& v) {
    std::string t;
    for (const auto& x : v) t += (t.empty() ? "" : ", ") + x;
    return "[" + t + "]";
  };
  std::vector<std::string> q;
  for (double x : a.q) q.push_back(io::format_double(x));
  const std::string m = a.simulate ? "simulate." : a.gear_range ? "gear_range." : a.workspace ? "workspace." : "state.";
  if (!a.q.empty()) src->set(m + "q_rad", list(q), "cli (--q)");
  if (a.workspace) {
    src->set(m + "grid", std::to_string(a.grid), a.grid_given ? "cli (--grid)" : "default");
    src->set(m + "evaluations", std::to_string(a.evaluations), a.evaluations_given ? "cli (--evaluations)" : "default");
    src->set(m + "budget_s", io::format_double(a.budget_s), a.budget_given ? "cli (--budget)" : "default");
  }
  if (!a.simulate && !a.gear_range) return;
  if (!a.sim.steps.empty()) src->set(m + "step", list(a.sim.steps), "cli (--step)");
  if (!a.sim.moves.empty()) {
    src->set(m + "move", list(a.sim.moves), "cli (--move)");
    src->set(m + "profile", a.sim.profile.empty() ? "minimum-jerk" : a.sim.profile, from("--profile"));
  }
  if (!a.sim.trajectory.empty()) src->set(m + "trajectory", a.sim.trajectory, "cli (--trajectory)");
  src->set(m + "gravity", a.gravity, from("--gravity"));
  if (a.gear_range) {
    src->set(m + "voltage_headroom", io::format_double(a.voltage_headroom), from("--voltage-headroom"));
    src->set(m + "holding", a.holding, from("--holding"));
    return;
  }
  src->set(m + "duration_s", io::format_double(a.sim.duration_s), from("--duration"));
  src->set(m + "sample_rate_hz", io::format_double(a.sim.sample_rate_hz) + (a.sim.sample_rate_hz > 0 ? "" : " (continuous loop)"),
           from("--sample-rate"));
  if (!(a.sim.sample_rate_hz > 0)) src->set(m + "dt_s", std::isnan(a.sim.dt_s) ? "0.001" : io::format_double(a.sim.dt_s), from("--dt"));
  src->set(m + "loop_gain_V_per_rad", a.sim.loop_gains.empty() ? "each joint's loop_gain_V_per_rad" : list(a.sim.loop_gains),
           from("--loop-gain"));
  src->set(m + "controller", a.sim.controller.empty() ? "each joint's controller" : a.sim.controller, from("--controller"));
  src->set(m + "feedforward", a.sim.feedforward, from("--feedforward"));
}

int run_arm(const ArmArgs& args) {
  check_combination(args);
  io::ArmConfig cfg = pipeline::load_arm_with_overrides(args.config, args.set);
  ArmArgs a = args;  // a --q of every joint holds the held ones there and keeps the motorised ones'
  a.q = io::split_full_pose(&cfg, a.q, "--q");
  // A simulation's warnings (r.warnings) include the config's: printed once, after the run.
  if (!a.simulate || a.print_config)
    for (const auto& w : cfg.warnings) std::cerr << "warning: " << w << "\n";
  if (a.print_config) {
    add_run_sources(a, &cfg.sources);
    std::cout << cfg.sources.to_text();
    return 0;
  }
  if (a.simulate) return run_simulate(a, cfg);
  if (a.gear_range) return run_gear_range(a, cfg);
  return a.workspace ? run_workspace(a, cfg) : run_state(a, cfg);
}

// --simulate's and --gear-range's options (the lists tell the callback which were given).
void add_simulate_options(CLI::App* sub, ArmArgs* a, std::vector<CLI::Option*>* sim, std::vector<CLI::Option*>* gear) {
  sim->push_back(sub->add_option("--step", a->sim.steps,
                                "With --simulate: JOINT=RAD, that joint's reference steps by RAD at t = 0 (repeatable), "
                                "e.g. --step joint2=0.5"));
  sim->push_back(sub->add_option("--move", a->sim.moves,
                                "With --simulate: JOINT=DELTA_RAD:DURATION_S, a rest-to-rest move of that joint starting "
                                "at t = 0 (repeatable), e.g. --move joint2=1:1"));
  sim->push_back(sub->add_option("--profile", a->sim.profile,
                                "With --move: minimum-jerk (default, quintic) or trapezoid (velocity trapezoid, T/3 "
                                "ramps), e.g. --profile trapezoid")
                    ->check(CLI::IsMember({"minimum-jerk", "trapezoid"})));
  sim->push_back(sub->add_option("--trajectory", a->sim.trajectory,
                                "With --simulate: a reference CSV, columns time_s and <joint>_position_rad, e.g. "
                                "--trajectory task.csv")
                    ->check(kExistingFile));
  sim->push_back(sub->add_option("--duration", a->sim.duration_s, "With --simulate: simulated time [s] (default 1), e.g. --duration 2"));
  sim->push_back(sub->add_option("--gravity", a->gravity, "With --simulate: on (default) or off")
                    ->check(CLI::IsMember({"on", "off"})));
  sim->push_back(sub->add_option("--sample-rate", a->sim.sample_rate_hz,
                                "With --simulate: position-loop rate [Hz], voltage held per period; 0 = continuous loop; "
                                "default: the config's analysis.sample_rate_hz (a designed arm's), else 0; e.g. --sample-rate 1000"));
  sim->push_back(sub->add_option("--dt", a->sim.dt_s,
                                "With --simulate and a continuous loop: record interval [s] (default 1e-3)"));
  sim->push_back(sub->add_option("--loop-gain", a->sim.loop_gains,
                                "With --simulate: Kp [V/rad] of V = Kp (q_ref - q), for all joints (--loop-gain 250) or "
                                "one (--loop-gain joint2=400; repeatable, later wins); default: each joint's loop_gain_V_per_rad key (1, unity feedback, unless set)"));
  sim->push_back(sub->add_option("--controller", a->sim.controller,
                                "With --simulate: every joint's controller p, pd or pid (default: each joint's controller "
                                "key, else p); gains from the joint keys derivative_gain_V_s_per_rad, "
                                "integral_gain_V_per_rad_s, derivative_filter_s; the PID's integral has anti-windup (conditional "
                                "integration: held while the amplifier limits and the error pushes further into the limit), "
                                "e.g. --controller pid")
                     ->check(CLI::IsMember(model::controller_names())));
  sim->push_back(sub->add_option("--feedforward", a->sim.feedforward,
                                "With --simulate: none (default, unless the config's arm.feedforward says otherwise), gravity (adds R g(q_ref) / (n Kt) volts, the voltage "
                                "that holds the arm at the reference) or gravity+task (and the reference's velocity "
                                "and acceleration through each joint's model, for a --move or --trajectory), e.g. --feedforward gravity")
                     ->check(CLI::IsMember(analysis::feedforward_names())));
  sub->add_flag("--gear-range", a->gear_range,
                "The gear ratios each joint's drive can execute the --move/--trajectory task with (ideal tracking; "
                "exit 1 naming the conflicting limits when a joint has none)");
  gear->push_back(sub->add_option("--voltage-headroom", a->voltage_headroom,
                                 "With --gear-range: fraction of the supply kept for the loop (default 0.1), e.g. --voltage-headroom 0.2")
                     ->check(CLI::Range(0.0, 0.99)));
  gear->push_back(sub->add_option("--holding", a->holding,
                                 "With --gear-range: the gravity torque each joint must hold with its continuous current: "
                                 "workspace (default, the worst pose over the joint limits) or task")
                     ->check(CLI::IsMember({"workspace", "task"})));
}

void add_arm_command(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<ArmArgs>();
  CLI::App* sub = app.add_subcommand("arm", "Rigid-body arm (URDF or DH): M, C q', g at a state, --workspace, --simulate (coupled loops), --gear-range");
  sub->footer(
      "The arm's rigid-body dynamics, tau = M(q) q'' + C(q, q') q' + g(q), link side, SI, computed with\n"
      "Orocos KDL from a URDF (arm.urdf) or a DH table (arm.dh) plus motor data per joint (configs/README.md,\n"
      "\"Rigid-body arm\"). M includes each rotor's n^2 Jm on the diagonal, M_link does not.\n"
      "At a state: --q (rad), optional --qd (rad/s) and --qdd (rad/s^2), one value per joint, base to tip;\n"
      "prints M, M_link, coriolis C(q, q') q', gravity g(q) and torque = M q'' + coriolis + gravity [N m].\n"
      "--workspace: per joint over the joint limits, the link inertia M_ii's min and max with the poses, the\n"
      "joint model's reflected inertia J = n Jm + M_ii / n (eq. 19), the largest |g_i| and the coupling\n"
      "max |M_ij| / M_ii, over the joints that change them (all but a base whose axis is vertical); a continuous\n"
      "joint, or a range of 2 pi or more, over one period (M and g are 2 pi-periodic). By default a grid of 73\n"
      "points per joint when that is at most 200000 evaluations (3-joint arms), else a Halton sample plus a\n"
      "local refinement of each extreme from its 4 best distinct poses within 200000 evaluations in all\n"
      "(--evaluations N); the report says how many refinements agreed (to 1e-6 relative in value); an extreme\n"
      "not yet confirmed is refined further, from where its refinements stopped and from spare distinct starts,\n"
      "within the same budget. --grid N forces a full grid. A request\n"
      "estimated (from a measured evaluation) over --budget SECONDS (default 10) is refused before it starts.\n"
      "--simulate: the coupled arm, every motor with L di/dt = V - R i - n Ke q', gear, rotor n^2 Jm, viscous\n"
      "friction, under each joint's position loop V = Kp (q_ref - q) (the paper's unity feedback, Kp = 1 V/rad\n"
      "unless the joint sets loop_gain_V_per_rad or --loop-gain does), from rest at --q (default 0) with the --step references applied at t = 0,\n"
      "or --move JOINT=DELTA_RAD:DURATION_S rest-to-rest moves from t = 0 (--profile minimum-jerk, the quintic\n"
      "q0 + D (10 s^3 - 15 s^4 + 6 s^5), s = t/T, or trapezoid: accelerate T/3, cruise, decelerate T/3), or a\n"
      "--trajectory FILE.csv (time_s, <joint>_position_rad, a natural cubic spline; excite's _velocity_rad_s and\n"
      "_acceleration_rad_s2 columns allowed, any other column refused; joints not named stay at --q: 'still');\n"
      "the amplifier of each joint with drive keys (supply_voltage_V, peak_current_A; configs/README.md): the\n"
      "voltage clamped to +-supply and an ideal current limiter at +-peak; per joint the peak applied and\n"
      "commanded voltage, peak and rms current, peak motor speed n |q'| and the fraction of loop instants at a\n"
      "limit, with a warning for each rating exceeded (rms over continuous_current_A, speed over\n"
      "max_motor_speed_rad_s); moves and trajectories also get max and end tracking errors (% of the move; a\n"
      "trajectory's: of its peak-to-peak range);\n"

      "dopri5 (Boost.Odeint, error control 1e-8), one integration per loop period (--sample-rate: the voltage\n"
      "is held over the period) or per --dt record interval (continuous loop). Beside it the independent-joint\n"
      "prediction: each joint alone, its linear third-order model at J = n Jm + M_ii(q0) / n, no coupling, no\n"
      "gravity. Per joint: max_error_rad = max_t |q_ref(t) - q(t)| (a move's or trajectory's reference at each\n"
      "instant), overshoot_pct, settling_s (2 % band, against the final reference) of both\n"
      "('not settled within D s' when still outside the band at --duration D; JSON: settling_s null,\n"
      "settled false; settled null when the coupled run stopped early);\n"
      "overshoot, like settling, is over --duration only: for a step not settled it is the overshoot so far\n"
      "(e.g. '31.4 (not settled)' in the table; the JSON number with settled false), not the step's;\n"
      "coupling_torque_ratio_max = max_t |sum_{j!=i} M_ij q''_j + (C q')_i + g_i| / max_t |(M_ii + n^2 Jm) q''_i|,\n"
      "the torque the joint's own model leaves out against the torque its own inertia takes;\n"
      "prediction_error_rad = max_t |q_independent - q_coupled|. --out: CSV of time_s and per joint position,\n"
      "velocity, current, voltage (coupled, applied), then each joint's independent position, then each joint's\n"
      "reference and commanded voltage (before the amplifier); --plot: both against time, with the reference.\n"
      "--gear-range: per joint the gear ratios n at which its drive executes the --move/--trajectory task with ideal\n"
      "tracking (inverse dynamics along it): peak current <= peak_current_A, rms current <= continuous_current_A,\n"
      "R i + L di/dt + n Ke q' <= (1 - --voltage-headroom) supply_voltage_V, n |q'| <= max_motor_speed_rad_s, and\n"
      "holding the worst gravity torque (--holding workspace|task) within continuous_current_A; which limit binds at\n"
      "each end, and the task's demand at the config's n; no ratio: exit 1 naming the limits that conflict.\n"
      "Held joints: a moving joint without motor data (no arm.joints.<name>) is held still by its gearbox at\n"
      "arm.hold_rad (else 0, or the middle of its range when 0 is outside it): every command works on the\n"
      "motorised joints with the held ones locked; --q takes the motorised joints' values, or all joints' (the\n"
      "held ones then held there); every output names both (JSON motorised_joints, held_joints with the angle and\n"
      "the torque that holds it at rest, and its largest over the run (--simulate) or over the motorised joints'\n"
      "workspace (--workspace); a table line); a --step,\n"
      "--move or --loop-gain on a held joint is refused (exit 2).\n"
      "Examples:\n"
      "  jointdyn arm configs/puma560.yaml --q 0,0.5,-1 --qd 1,0,0\n"
      "  jointdyn arm configs/panda_shoulder_elbow.yaml --q 0,0,0,-1.2,0,1.57,0.78 --format json\n"
      "  jointdyn arm configs/paper_arm_dh.yaml --q 0,0.3,0.5 --qdd 1,1,1 --format json\n"
      "  jointdyn arm configs/puma560.yaml --workspace --grid 37 --format json\n"
      "  jointdyn arm configs/puma560.yaml --workspace --set joint2.gear_ratio=80   # a motor key changed for this run\n"
      "  jointdyn arm configs/puma560.yaml --workspace --evaluations 20000 --budget 5\n"
      "  jointdyn arm configs/paper_arm_urdf.yaml --workspace --plot inertia.svg\n"
      "  jointdyn arm configs/puma560.yaml --simulate --step joint2=0.5 --step joint3=-0.5 --duration 1 --loop-gain 250 --sample-rate 1000 --out sim.csv\n"
      "  jointdyn arm configs/puma560.yaml --simulate --q 0,0.3,-0.5 --step joint1=1 --duration 2 --gravity off --loop-gain 150 --format json\n"
      "  jointdyn arm configs/puma560_re40.yaml --simulate --move joint2=1:1 --move joint3=-0.5:1 --duration 1.5 --loop-gain 100 --sample-rate 1000 --units rpm\n"
      "  jointdyn arm configs/puma560_re40.yaml --simulate --trajectory configs/puma560_re40_task.csv --duration 1.5 --loop-gain 100 --format json\n"
      "  jointdyn arm configs/puma560_re40.yaml --gear-range --move joint1=1:1 --move joint2=1:1 --move joint3=1:1 --format json");
  sub->add_option("config,--config", args->config, "Arm config (YAML with arm.urdf or arm.dh)")
      ->required()
      ->check(kExistingFile);
  const std::map<std::string, Format> fmts{{"table", Format::Table}, {"json", Format::Json}};
  sub->add_option("--format", args->format, "Output format: table (default) or json")
      ->transform(choice_of(fmts));
  sub->add_option("--out", args->out, "Also write the report to this file; with --simulate: the CSV (e.g. --out sim.csv)");
  sub->add_flag("--print-config", args->print_config,
                "Print the effective settings with where each came from (default, file:line, cli) and exit");
  sub->add_option("--set", args->set,
                  "Set a motor key of every joint (KEY=VALUE) or of one (JOINT.KEY=VALUE), in every mode, before "
                  "anything is computed, e.g. --set joint2.gear_ratio=80 (repeatable; keys as configs/README.md)");
  sub->add_option("--q", args->q, "Joint angles [rad], one per joint base to tip, e.g. --q 0,0.5,-1")->delimiter(',');
  sub->add_option("--qd", args->qd, "Joint speeds [rad/s] (default 0), e.g. --qd 1,0,0")->delimiter(',');
  sub->add_option("--qdd", args->qdd, "Joint accelerations [rad/s^2] (default 0), e.g. --qdd 0,2,0")->delimiter(',');
  sub->add_flag("--workspace", args->workspace, "Workspace table over the joint limits instead of one state");
  CLI::Option* grid = sub->add_option("--grid", args->grid,
                                      "With --workspace: a full grid of N points per joint over its range, ends "
                                      "included (the default for 3-joint arms is 73 x 73); refused when over --budget, "
                                      "e.g. --grid 37")
                           ->check(CLI::Range(2, 2000));
  CLI::Option* evaluations =
      sub->add_option("--evaluations", args->evaluations,
                      "With --workspace: the search's budget of evaluations (M and g at one pose; default 200000: a "
                      "Halton sample of half, the other half for refining), e.g. --evaluations 1000000")
          ->check(CLI::Range(1000L, 1000000000L));
  CLI::Option* budget = sub->add_option("--budget", args->budget_s,
                                        "With --workspace: refuse, before starting, a grid or search estimated to take "
                                        "longer than this [s] (default 10), e.g. --budget 60")
                            ->check(CLI::PositiveNumber);
  sub->add_option("--plot", args->plot,
                  plot_option_help("maps of each M_ii over the joints that change it (with --workspace), or each joint's coupled "
                                   "and independent position against time (with --simulate)"));
  sub->add_flag("--simulate", args->simulate,
                "Coupled simulation of --step/--move/--trajectory references from rest at --q, with the amplifiers' limits, beside the independent-joint prediction");
  std::vector<CLI::Option*> sim, gear;
  add_simulate_options(sub, args.get(), &sim, &gear);
  add_units_option(sub, &args->units);
  sim.push_back(sub->get_option("--units"));
  sub->callback([args, exit_code, grid, evaluations, budget, sim, gear]() {
    args->grid_given = grid->count() > 0;
    args->evaluations_given = evaluations->count() > 0;
    args->budget_given = budget->count() > 0;
    for (CLI::Option* o : gear)
      if (o->count() > 0) args->gear_flags_given.push_back(o->get_name());
    for (CLI::Option* o : sim)
      if (o->count() > 0) args->sim_flags_given.push_back(o->get_name());
    *exit_code = run_arm(*args);
  });
}

}  // namespace
JOINTDYN_REGISTER_COMMAND(35, add_arm_command);
}  // namespace jointdyn::cli
