// jointdyn/python/arm_module.cpp: the Python module's arm(): `jointdyn arm CONFIG --format json`
// through the CLI's pipeline functions (pipeline/arm.hpp, pipeline/arm_simulation.hpp,
// pipeline/drive_design.hpp), with the CLI's refusals of misplaced options.
#include "core/error.hpp"
#include "io/config/arm_config.hpp"
#include "pipeline/arm.hpp"
#include "pipeline/arm_held.hpp"
#include "pipeline/arm_json.hpp"
#include "pipeline/arm_simulation.hpp"
#include "pipeline/config_overrides.hpp"
#include "pipeline/drive_design.hpp"
#include "python/module_common.hpp"

namespace jointdyn::python {

//! `jointdyn arm CONFIG --format json`: the dynamics at q (qd, qdd), --workspace, --simulate or
//! --gear-range, through the CLI's pipeline functions and with its refusals of misplaced options.
py::object arm(const std::string& config, const py::kwargs& kw) {
  const Options o("arm", kw, {"q", "qd", "qdd", "workspace", "simulate", "gear_range", "grid", "evaluations", "budget",
                              "step", "move", "profile", "trajectory", "duration", "gravity", "sample_rate", "dt",
                              "loop_gain", "holding", "voltage_headroom", "controller", "feedforward", "set"});
  bool workspace = false, simulate = false, gear_range = false, gravity = true;
  o.get("workspace", &workspace);
  o.get("simulate", &simulate);
  o.get("gear_range", &gear_range);
  o.get("gravity", &gravity);
  if (int(workspace) + int(simulate) + int(gear_range) > 1)
    throw InputError("--simulate", "give one of workspace, simulate, gear_range");
  std::vector<double> q, qd, qdd;
  o.get("q", &q);
  o.get("qd", &qd);
  o.get("qdd", &qdd);
  const auto refuse_others = [&](const std::vector<std::string>& names, const std::string& where) {
    for (const auto& n : names)
      if (o.has(n)) throw InputError("--" + n, "belongs to " + where);
  };
  const std::vector<std::string> task{"step",        "move",     "profile",    "trajectory", "duration",
                                      "sample_rate", "dt",       "loop_gain",  "controller", "feedforward"};
  // --set on the motors before anything is computed, as the CLI (pipeline::load_arm_with_overrides).
  const io::ArmConfig cfg = pipeline::load_arm_with_overrides(config, o.has("set") ? set_texts(o.raw("set")) : std::vector<std::string>{});
  io::Json j;
  if (simulate || gear_range) {
    refuse_others({"grid", "evaluations", "budget"}, "--workspace");
    if (!qd.empty() || !qdd.empty()) throw InputError(qd.empty() ? "--qdd" : "--qd", "the task starts at rest from --q");
    pipeline::ArmSimulateRequest r;
    if (o.has("step")) r.steps = texts(o.raw("step"));
    if (o.has("move")) r.moves = texts(o.raw("move"));
    o.get("profile", &r.profile);
    o.get("trajectory", &r.trajectory);
    r.q0_rad = q;
    r.gravity = gravity;
    if (simulate) {
      refuse_others({"holding", "voltage_headroom"}, "--gear-range");
      o.get("duration", &r.duration_s);
      o.get("sample_rate", &r.sample_rate_hz);
      o.get("dt", &r.dt_s);
      o.get("controller", &r.controller);    // as --controller / --feedforward
      o.get("feedforward", &r.feedforward);
      if (o.has("loop_gain"))
        r.loop_gains = py::isinstance<py::str>(o.raw("loop_gain")) || py::isinstance<py::list>(o.raw("loop_gain"))
                           ? texts(o.raw("loop_gain"))
                           : std::vector<std::string>{num_text(py::cast<double>(o.raw("loop_gain")))};
      pipeline::ArmSimulateResult res;
      {
        py::gil_scoped_release unlocked;
        res = pipeline::simulate_arm(cfg, r);
      }
      j = pipeline::simulation_json_with_held(cfg, res);
    } else {
      refuse_others({"step", "duration", "sample_rate", "dt", "loop_gain", "controller", "feedforward"}, "--simulate");
      pipeline::DriveDesignRequest g;
      g.task.moves = r.moves;
      g.task.profile = r.profile;
      g.task.trajectory = r.trajectory;
      g.task.q0_rad = q;
      g.gravity = gravity;
      o.get("holding", &g.holding);
      o.get("voltage_headroom", &g.search.voltage_headroom);
      j = pipeline::gear_range_json_with_held(cfg, pipeline::drive_gear_intervals(cfg, g), q);
    }
  } else {
    refuse_others(task, "--simulate");
    refuse_others({"holding", "voltage_headroom"}, "--gear-range");
    if (workspace) {
      if (!q.empty() || !qd.empty() || !qdd.empty())
        throw InputError("--workspace", "searches over the joint limits: give it without --q/--qd/--qdd");
      pipeline::WorkspaceRequest w;
      if (o.has("grid") && o.has("evaluations"))
        throw InputError("--grid", "give either --grid N (a full grid) or --evaluations N (the search's budget)");
      // As the CLI: a given grid is a grid (refused when it cannot finish in the budget), a given
      // evaluation count the sampled search.
      if (o.get("grid", &w.options.grid)) w.options.method = analysis::WorkspaceMethod::Grid, w.flag = "--grid";
      if (o.get("evaluations", &w.options.evaluations))
        w.options.method = analysis::WorkspaceMethod::Search, w.flag = "--evaluations";
      o.get("budget", &w.budget_s);
      pipeline::WorkspaceRun run;
      {
        py::gil_scoped_release unlocked;
        run = pipeline::run_workspace(cfg, w);
      }
      j = pipeline::workspace_json_with_held(cfg, run);
    } else {
      refuse_others({"grid", "evaluations", "budget"}, "--workspace");
      if (q.empty())
        throw InputError("arm", "give --q Q1,Q2,... (dynamics at a state), --workspace, --simulate or --gear-range (see jointdyn arm --help)");
      j = pipeline::state_json_with_held(cfg, pipeline::arm_state(cfg, q, qd, qdd));
    }
  }
  return to_python(j);
}

}  // namespace jointdyn::python
