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
#include "cli/design_presentation.hpp"
#include "core/error.hpp"
#include "design/optimize.hpp"
#include "io/design_config.hpp"
#include "io/fit_result_info.hpp"
#include "io/output.hpp"
#include "io/plot.hpp"
#include "io/text.hpp"
#include "model/joint_fields.hpp"
#include "pipeline/design_joints.hpp"
#include "pipeline/design_json.hpp"
#include "pipeline/design_map.hpp"
#include "pipeline/robust_design.hpp"

namespace jointdyn::cli {
namespace {
using io::format_number;

struct DesignArgs {
  CommonArgs common;
  AnalysisArgs analysis;
  RateArgs rate;           //!< --rate / --computation-delay
  std::string model;        //!< --model FIT.yaml
  std::string joint;        //!< --joint NAME
  std::string preset;       //!< --preset paper|classic
  std::vector<std::string> vary;
  std::string objective;
  double min_peak_dB = std::numeric_limits<double>::quiet_NaN();
  std::string crossover_band;
  std::string global, local;
  long seed = -1;
  int global_evals = -1, local_evals = -1;
  int verify_grid = -1;
  std::string plot;
  std::string units;  //!< --units (table only): frequencies in rad/s or Hz
  std::vector<std::string> ranges;  //!< --range NAME=LO:HI
  std::string robust;               //!< --robust workspace[,fit:K]
  int check_points = -1;            //!< --check-points N
};

//! --vary n on a fit with --set Jm: J split into Jm and Jl = n0 (J - n0 Jm) (and B with Bm).
struct GearFromFit {
  double n0 = 1.0, J = 0.0, Jm = 0.0, Jl = 0.0;
  double B = 0.0;
  double Bm = std::numeric_limits<double>::quiet_NaN(), Bl = std::numeric_limits<double>::quiet_NaN();
  bool B_designed = false;  //!< B is a design variable (its fitted value is only the start)
  std::string text() const {
    std::string t = "  gear from fit: J = " + format_number(J, 6) + " kg m^2 fitted at n = " + format_number(n0, 6) +
                    ", Jm = " + format_number(Jm, 6) + " (--set): Jl = n (J - n Jm) = " + format_number(Jl, 6) +
                    " kg m^2, so J(n) = n Jm + Jl/n; ";
    t += B_designed && std::isnan(Bm) ? "B is designed (the fitted " + format_number(B, 6) + " N m s/rad is the start)\n"
         : std::isnan(Bm) ? "B kept as the fitted link-side total " + format_number(B, 6) +
                              " N m s/rad at every n (--set Bm= splits it)\n"
                        : "Bm = " + format_number(Bm, 6) + ": Bl = n (B - n Bm) = " + format_number(Bl, 6) +
                              " N m s/rad, so B(n) = n Bm + Bl/n\n";
    return t;
  }
  io::Json json() const {
    return {{"n_fit", n0}, {"J_fit", io::json_number(J)}, {"Jm", io::json_number(Jm)}, {"Jl", io::json_number(Jl)},
            {"B_fit", io::json_number(B)}, {"Bm", io::json_number(Bm)}, {"Bl", io::json_number(Bl)}};
  }
};

std::string unit_of(const std::string& var) {
  const model::JointField* f = model::find_joint_field_by_name(var);
  return f ? f->unit : "";
}

std::string objective_unit(const std::string& name) { return pipeline::objective_unit(name); }


std::string num(double v) { return io::format_double(v); }

using JointRun = pipeline::JointDesign;

// --plot: the objective over the (B, n) log box (or over one variable), feasible region's
// boundary and the optimum marked (pipeline::design_map computes them). One panel per joint.
std::string map_panel(const pipeline::DesignMap& m, const std::string& b) {
  using io::format_double;
  std::string body;
  const std::string unit = objective_unit(m.objective_name);
  if (m.two_variables()) {
    const size_t nx = m.xs.size();
    body += "$map" + b + " << EOD\n";
    for (size_t j = 0; j < m.ys.size(); ++j) {
      for (size_t i = 0; i < nx; ++i) {
        const size_t k = j * nx + i;
        body += format_double(std::log10(m.xs[i])) + " " + format_double(std::log10(m.ys[j])) + " " +
                (m.feasible[k] && std::isfinite(m.objective[k]) ? format_double(m.objective[k]) : "NaN") + "\n";
      }
      body += "\n";
    }
    body += "EOD\n$edge" + b + " << EOD\n";
    for (const auto& e : m.boundary_log10) body += format_double(e[0]) + " " + format_double(e[1]) + "\n";
    body += "EOD\n";
    body += "set title \"joint " + m.joint + ": " + m.objective_name + " (" + unit +
            ") over the feasible region (white: infeasible)\"\n";
    body += "set xlabel 'log10 " + m.x_name + " [" + unit_of(m.x_name) + "]'\n";
    body += "set ylabel 'log10 " + m.y_name + "'\nset key below\n";
    body += "set xrange [" + format_double(std::log10(m.xs.front())) + ":" + format_double(std::log10(m.xs.back())) +
            "]\nset yrange [" + format_double(std::log10(m.ys.front())) + ":" + format_double(std::log10(m.ys.back())) +
            "]\n";
    body += "set palette rgb 33,13,10\n";
    body += "plot $map" + b + " using 1:2:3 with image notitle, $edge" + b +
            " using 1:2 with points pt 7 ps 0.25 lc rgb 'black' title 'feasible boundary', '-' using 1:2 with "
            "points pt 8 ps 2.5 lw 3 lc rgb 'black' title 'optimum'\n" +
            format_double(std::log10(m.optimum_x)) + " " + format_double(std::log10(m.optimum_y)) + "\ne\n";
    return body;
  }
  body += "$line" + b + " << EOD\n";
  for (size_t i = 0; i < m.xs.size(); ++i)
    body += format_double(m.xs[i]) + " " + format_double(m.objective[i]) + " " + (m.feasible[i] ? "1" : "0") + "\n";
  body += "EOD\n";
  body += "set title \"joint " + m.joint + ": " + m.objective_name + " against " + m.x_name +
          " (thick: feasible)\"\nset logscale x\nset format x '10^{%L}'\nset xlabel '" + m.x_name + " [" +
          unit_of(m.x_name) + "]'\nset ylabel '" + m.objective_name + " [" + unit + "]'\nset key below\n";
  body += "plot $line" + b + " using 1:2 with lines lw 1 lc rgb 'gray' title 'objective', $line" + b +
          " using 1:($3 > 0 ? $2 : NaN) with lines lw 4 lc rgb 'blue' title 'feasible', '-' using 1:2 with points "
          "pt 7 ps 1.5 lc rgb 'red' title 'optimum'\n" +
          format_double(m.optimum_x) + " " + format_double(m.optimum_objective) +
          "\ne\nunset logscale x\nset format x '% h'\n";
  return body;
}

// Staged in *outputs; false with *error when gnuplot is missing or fails.
bool draw_map(const std::vector<JointRun>& runs, const std::string& path, io::OutputSet* outputs, std::string* error) {
  const size_t np = runs.size();
  std::string body = "set multiplot layout " + std::to_string(np) + ",1\n";
  int block = 0;
  for (const auto& r : runs)
    if (const auto m = pipeline::design_map(r.problem, r.summary)) body += map_panel(*m, std::to_string(++block));
  body += "unset multiplot\n";
  // Taller canvas for several joints.
  const bool png = path.size() >= 4 && path.substr(path.size() - 4) == ".png";
  io::PlotJob job;
  job.terminal = std::string(png ? "pngcairo size 900," : "svg size 900,") + std::to_string(420 * std::max<size_t>(1, np)) +
                 (png ? " enhanced font 'Helvetica,10'" : " dynamic enhanced font 'Helvetica,11'");
  job.script = body;
  return io::draw_plot(job, path, outputs, error);
}

//! --set Jm= / Bm= given with --model (NaN: not given).
struct MotorParts {
  double Jm = std::numeric_limits<double>::quiet_NaN();
  double Bm = std::numeric_limits<double>::quiet_NaN();
  std::string Jm_text, Bm_text;
};

std::vector<std::string> take_motor_parts(const std::vector<std::string>& set, MotorParts* m) {
  std::vector<std::string> rest;
  for (const auto& kv : set) {
    const auto eq = kv.find('=');
    const model::JointField* f = model::find_joint_field(io::trim(kv.substr(0, eq == std::string::npos ? 0 : eq)));
    double v = 0.0;
    const bool jm = f && std::string(f->name) == "Jm", bm = f && std::string(f->name) == "Bm";
    if ((jm || bm) && io::parse_double(kv.substr(eq + 1), &v)) {
      if (!(v >= 0.0) || !std::isfinite(v) || (jm && !(v > 0.0)))
        throw InputError("--set " + kv, std::string("'") + f->name + "' should be a finite number " + (jm ? "> 0" : ">= 0"));
      (jm ? m->Jm : m->Bm) = v;
      (jm ? m->Jm_text : m->Bm_text) = kv;
    } else {
      rest.push_back(kv);
    }
  }
  return rest;
}

bool n_is_varied(const io::DesignSettings& ds) {
  for (const auto& v : ds.variables)
    if (v.name == "n" && (v.discrete() ? v.choices.size() > 1 : v.hi > v.lo)) return true;
  return false;
}

// A design on a fit needs every parameter it does not vary; those the data did not determine
// make the answer depend on arbitrary values: exit 2 and name them.
void refuse_undetermined(const std::optional<io::FitResultInfo>& fit, const io::DesignSettings& ds,
                         const std::vector<std::string>& set, const std::string& path) {
  if (!fit || fit->undetermined.empty()) return;
  std::string missing;
  for (const auto& u : fit->undetermined) {
    bool given = false;
    for (const auto& v : ds.variables) given = given || v.name == u;
    for (const auto& kv : set) {
      const model::JointField* f = model::find_joint_field(io::trim(kv.substr(0, kv.find('='))));
      given = given || (f && f->name == u);
    }
    if (!given) missing += (missing.empty() ? "" : ", ") + u;
  }
  if (missing.empty()) return;
  throw InputError(fit->undetermined_where.empty() ? path : fit->undetermined_where,
                   "this design needs " + missing + " individually, which the fit could not determine (" + path +
                       " fit.undetermined): its values are one of many that fit the data equally well, so a design "
                       "on them would be arbitrary. margins, bode and sweep of " + path +
                       " still work (they need only the determined combinations b0, a1, a0). Give datasheet "
                       "values with --set NAME=VALUE, or fit data that determine them (e.g. with a current channel)");
}

// Varying n on a fit: the fit knows J = n0 Jm + Jl/n0 only at its own n0; split it with Jm.
std::optional<GearFromFit> gear_from_fit(const std::string& path, const MotorParts& m, const io::DesignSettings& ds,
                                         io::ModelConfig* cfg) {
  const bool varied = n_is_varied(ds);
  if (!varied) {
    if (!m.Jm_text.empty() || !m.Bm_text.empty())
      throw InputError("--set " + (m.Jm_text.empty() ? m.Bm_text : m.Jm_text),
                       "the motor part of " + path + "'s fitted totals has no effect unless the gear ratio is varied "
                       "(--vary n=LO:HI or n=V1,V2,...)");
    return std::nullopt;
  }
  model::JointParams& j = cfg->joints.at(0);
  if (std::isnan(m.Jm))
    throw InputError(path, "--vary n on a fitted model needs the motor inertia Jm: the fit knows only the lumped J = "
                           "n Jm + Jl/n = " + io::format_number(model::lump(j).J, 6) + " kg m^2 at its gear ratio n = " +
                           io::format_number(j.gear_ratio, 6) + ", so without Jm a new n would change only the "
                           "back-EMF term. Give it from the motor's datasheet: --set Jm=KG_M2 (rotor + gear, motor "
                           "side); --set Bm=NMS_PER_RAD splits the damping the same way");
  GearFromFit g;
  const model::Lumped<double> l = model::lump(j);
  g.n0 = j.gear_ratio;
  g.J = l.J;
  g.B = l.B;
  g.Jm = m.Jm;
  g.Bm = m.Bm;
  for (const auto& v : ds.variables) g.B_designed = g.B_designed || v.name == "B";
  std::string why;
  model::JointParams split;
  if (!model::split_at_gear(j, m.Jm, m.Bm, &split, &why)) throw InputError("--set " + m.Jm_text, why);
  g.Jl = split.link_inertia_kg_m2;
  g.Bl = std::isnan(m.Bm) ? std::numeric_limits<double>::quiet_NaN() : split.link_damping_Nms_per_rad;
  j = split;
  cfg->sources.set("joint.link_inertia_kg_m2", io::format_double(g.Jl), "derived: Jl = n (J - n Jm) from --set Jm");
  return g;
}

//! The effective config and design settings: CLI > YAML > defaults, each value's origin recorded.
struct DesignInputs {
  io::ModelConfig cfg;
  io::DesignSettings ds;
  std::optional<io::FitResultInfo> fit;  //!< --model's fit: section
  std::optional<GearFromFit> gear;       //!< n varied on a fit: the motor/link split
  std::optional<std::vector<pipeline::JointWorkspace>> workspaces;  //!< a rigid-body arm config (DH / URDF)
};

// A rigid-body arm config (arm.dh / arm.urdf, read by `jointdyn arm`): its motors as the joints,
// Jl at the nominal pose, and each joint's link inertia over the workspace for --robust workspace.
io::ModelConfig load_rigid_arm(const CommonArgs& a, std::optional<std::vector<pipeline::JointWorkspace>>* ws) {
  if (!a.set.empty())
    throw InputError("--set " + a.set.front(), "--set is not applied to a rigid-body arm config (" + a.config +
                                                   "); change its arm.joints motor keys instead");
  if (!a.controller.empty())
    throw InputError("--controller " + a.controller, "--controller is not applied to a rigid-body arm config (" +
                                                         a.config + "); give its arm.controller key instead");
  const io::ArmConfig arm = io::load_arm_config(a.config);
  *ws = pipeline::rigid_arm_workspaces(arm.arm);
  return pipeline::rigid_arm_model_config(arm, **ws);
}

DesignInputs design_inputs(const DesignArgs& a) {
  if (a.common.config.empty() && a.model.empty())
    throw InputError("", "design needs a CONFIG (e.g. configs/paper_joint1.yaml) or --model FIT.yaml");
  CommonArgs ca = a.common;
  if (!a.model.empty()) ca.config = a.model;  // joints from the fitted model
  // On a fit (link-side totals), the motor parts Jm / Bm are not --set on the joint: they split it.
  MotorParts motor;
  if (!a.model.empty()) ca.set = take_motor_parts(ca.set, &motor);
  DesignInputs in;
  const bool rigid = a.model.empty() && !a.common.config.empty() && io::is_rigid_body_arm_config(a.common.config);
  const std::string& o = a.common.out;
  if (rigid && !o.empty() && !(o.size() >= 5 && o.substr(o.size() - 5) == ".json"))
    throw InputError("--out " + o, "a rigid-body arm config is designed to a JSON report only (--out DESIGN.json)");
  in.cfg = rigid ? load_rigid_arm(ca, &in.workspaces) : load_with_overrides(ca);
  if (!a.model.empty()) in.fit = io::load_fit_result_info(a.model);
  io::ModelConfig& cfg = in.cfg;
  const std::string settings_file = a.common.config.empty() ? a.model : a.common.config;
  if (!a.model.empty() && !a.common.config.empty()) {
    const io::ModelConfig base = io::load_model_config(a.common.config);
    cfg.analysis = base.analysis;  // analysis and design settings from CONFIG, joints from --model
    cfg.sources.set("joints", a.model, "cli (--model)");
  }
  apply_analysis_args(a.analysis, &cfg);
  apply_rate_args(a.rate, &cfg);
  in.ds = io::load_design_settings(settings_file, &cfg);
  io::DesignSettings& ds = in.ds;
  // CLI > YAML > defaults.
  if (!a.preset.empty()) {
    ds.constraints.preset = a.preset;
    cfg.sources.set("design.preset", a.preset, "cli (--preset)");
  }
  for (const auto& v : a.vary) io::apply_vary(v, &ds, &cfg.sources);
  if (!a.objective.empty()) {
    ds.objective = a.objective;
    cfg.sources.set("design.objective", a.objective, "cli (--objective)");
  }
  if (a.analysis.min_gm_dB > -1e299) ds.constraints.min_gm_dB = a.analysis.min_gm_dB;
  if (a.analysis.min_pm_deg > -1e299) ds.constraints.min_pm_deg = a.analysis.min_pm_deg;
  if (!std::isnan(a.min_peak_dB)) ds.constraints.min_peak_dB = a.min_peak_dB;
  if (!a.crossover_band.empty()) {
    analysis::MarginOptions band;
    parse_band(a.crossover_band, "--crossover-band", &band);
    if (!(band.band_lo_rad_s > 0.0) || !std::isfinite(band.band_hi_rad_s))
      throw InputError("--crossover-band " + a.crossover_band, "expected LO:HI with 0 < LO < HI < inf [rad/s]");
    ds.constraints.crossover_min_rad_s = band.band_lo_rad_s;
    ds.constraints.crossover_max_rad_s = band.band_hi_rad_s;
  }
  if (!a.global.empty()) design::parse_global_algorithm(a.global, &ds.options.global);
  if (!a.local.empty()) design::parse_local_algorithm(a.local, &ds.options.local);
  if (a.seed >= 0) ds.options.seed = static_cast<unsigned>(a.seed);
  if (a.global_evals >= 0) ds.options.global_max_evals = a.global_evals;
  if (a.local_evals >= 0) ds.options.local_max_evals = a.local_evals;
  if (a.verify_grid >= 0) ds.options.verify_grid = a.verify_grid;
  for (const auto& r : a.ranges) io::apply_range(r, &ds, &cfg.sources);
  if (!a.robust.empty()) io::apply_robust(a.robust, &ds, &cfg.sources);
  if (a.check_points >= 0) ds.robust.check_points = a.check_points;
  if (!a.model.empty()) {
    refuse_undetermined(in.fit, ds, a.common.set, a.model);
    in.gear = gear_from_fit(a.model, motor, ds, &cfg);
  }
  for (size_t i = 0; i < ds.variables.size(); ++i) {
    const std::string& v = ds.variables[i].name;
    const std::string where = i < ds.variable_where.size() && ds.variable_where[i] != "cli (--vary)"
                                  ? ds.variable_where[i] + ": design.vary." + v
                                  : "--vary " + v;
    refuse_shadowed_component(where, v, cfg, a.joint);
  }
  for (const auto& r : ds.ranges) {
    refuse_shadowed_component("--range " + r.name, r.name, cfg, a.joint);
    const model::JointField* f = model::find_joint_field(r.name);
    if (ds.robust_workspace && f && f->member == &model::JointParams::link_inertia_kg_m2)
      throw InputError("--range " + r.name, "--robust workspace already gives each joint its link inertia over the "
                                            "workspace; a --range of Jl as well would replace it: give one of them");
  }
  {
    std::string err;
    if (!ds.options.IsValid(&err)) throw InputError("design options", err);
  }
  // Built once up front so bad settings fail before any output (exit 2).
  const design::DesignProblem probe = io::make_design_problem(ds, cfg, 0);
  cfg.sources.set("design.constraints", [&] {
    std::string t;
    for (const auto& c : probe.constraints)
      t += (t.empty() ? "" : ", ") + std::string(design::to_string(c.kind)) + " " + num(c.bound);
    return t;
  }(), "preset " + ds.constraints.preset + " + overrides");
  return in;
}

//! --out: the designed model as a config (loadable by margins) or, for *.json, the JSON report.
void write_design(const std::string& o, const io::ModelConfig& cfg, const io::DesignSettings& ds,
                  const pipeline::DesignRun& run, const std::string& source, const std::string& json_text,
                  io::OutputSet* outputs) {
  if (o.size() >= 5 && o.substr(o.size() - 5) == ".json") {
    outputs->stage(o, json_text);
    return;
  }
  std::vector<model::JointParams> designed = cfg.joints;
  std::vector<std::string> header{"Designed by `jointdyn design` from " + source + " (preset " +
                                  ds.constraints.preset + ", objective " + ds.objective + ").",
                                  "Check it with: jointdyn margins " + o};
  for (const auto& r : run.joints) {
    designed[r.joint_index] = r.summary.joint;
    header.push_back(r.summary.BriefReport());
  }
  outputs->stage(o, io::designed_config_yaml(cfg, designed, header));
}

std::string csv_text(const pipeline::DesignRun& run) {
  std::vector<std::vector<std::string>> csv_rows{{"joint", "status", "objective", "objective_value", "B", "n",
                                                  "evaluations", "gm_db", "pm_deg", "wall_time_s"}};
  for (const auto& r : run.joints) {
    const auto& s = r.summary;
    const model::JointParams& jp = s.x.empty() ? r.problem.joint : s.joint;
    csv_rows.push_back({s.name, design::to_string(s.status), s.objective_name, num(s.objective),
                        num(design::get_design_param(jp, "B")), num(jp.gear_ratio), std::to_string(s.evaluations),
                        num(s.margins.gm_dB), num(s.margins.pm_deg), num(s.wall_time_s)});
  }
  return io::format_csv(csv_rows);
}

int run_design(const DesignArgs& a) {
  const DesignInputs in = design_inputs(a);
  const io::ModelConfig& cfg = in.cfg;
  const io::DesignSettings& ds = in.ds;
  if (a.common.print_config) {
    std::cout << cfg.sources.to_text();
    return 0;
  }
  if (ds.is_robust() && !a.plot.empty())
    throw InputError("--plot", "the objective map is drawn for a nominal design only (drop --range/--robust)");
  const std::string source = a.model.empty() ? a.common.config
                                             : (a.common.config.empty() ? a.model : a.common.config + " + " + a.model);
  const units::DisplayUnits shown = units::DisplayUnits::parse(a.units);
  io::Json joints = io::Json::array();
  std::string text = "jointdyn design: " + source + "\n" + (in.gear ? in.gear->text() : "");
  pipeline::DesignRun run;
  bool all_ok = true;
  if (ds.is_robust()) {
    // Robust: every constraint over the set; exit 1 unless each joint is certified.
    for (auto& r : pipeline::robust_design_joints(ds, cfg, a.joint, in.fit, in.workspaces ? &*in.workspaces : nullptr)) {
      joints.push_back(pipeline::robust_json(r, ds));
      text += robust_text(r, ds, shown);
      all_ok = all_ok && r.summary.ok();
      if (!r.summary.ok())
        std::cerr << "design: joint " << r.problem.name << ": " << (r.summary.design.ok() ? "not certified over the set" : r.summary.design.message) << "\n";
      run.joints.push_back({r.joint_index, r.problem, r.summary.design});
    }
  } else {
    run = pipeline::design_joints(ds, cfg, a.joint, [](const std::string& note) { std::cerr << "design: " << note << "\n"; });
    all_ok = run.all_ok();
    for (const auto& r : run.joints) {
      joints.push_back(pipeline::design_json(r, ds));
      text += summary_text(r, ds, shown);
    }
  }
  io::Json top{{"source", source}, {"units", "SI"}, {"joints", joints}};
  if (in.gear) top["gear_from_fit"] = in.gear->json();
  const std::string json_text = top.dump(2) + "\n";
  std::cout << (a.common.format == Format::Json  ? json_text
                : a.common.format == Format::Csv ? csv_text(run)
                                                 : text);
  std::cout.flush();
  // --out and --plot are committed together: a failed plot (exit 1) writes neither.
  io::OutputSet outputs;
  if (!a.common.out.empty() && all_ok) write_design(a.common.out, cfg, ds, run, source, json_text, &outputs);
  else if (!a.common.out.empty())
    std::cerr << "design: " << a.common.out << " not written (no feasible design for every joint)\n";
  if (!a.plot.empty() && all_ok) {
    std::string err;
    if (!draw_map(run.joints, a.plot, &outputs, &err)) {
      std::cerr << "design: " << err << "\ndesign: no output file written\n";
      return 1;
    }
  }
  outputs.commit();
  return all_ok ? 0 : 1;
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
      "is not sound practice. Defaults: vary B in [1e-5, 10] N m s/rad, n fixed at the config's value, objective\n"
      "peak:<analysis.peak_definition>; a design: section in the config sets all of these (keys: the header of\n"
      "src/io/design_config.hpp; every key is used in tests/data/design_gear_list.yaml). --vary B=V:V fixes B.\n"
      "Objectives: peak:paper | peak:kv | peak:band (dB), crossover (gain crossover) | bandwidth (closed loop).\n"
      "Exit 0 with a feasible design for every joint; 1 when a box is infeasible (the constraint that cannot be\n"
      "met and the best value reached are named), the solver fails or --plot cannot be drawn; 2 on bad input.\n"
      "--out and --plot are written together or not at all.\n"
      "Examples:\n"
      "  jointdyn design configs/paper_joint1.yaml --preset paper --verify-grid 2000\n"
      "  jointdyn design configs/paper_joint2.yaml --out design2.yaml && jointdyn margins design2.yaml\n"
      "  jointdyn design configs/paper_joint1.yaml --controller pd --set Tf=1e-3 --vary Kp=1:100 --vary Kd=1e-3:1\n"
      "  jointdyn design configs/design_arm.yaml --plot map.svg --format json\n"
      "  jointdyn design configs/paper_arm.yaml --vary B=1e-5:10 --vary n=1:100\n"
      "  jointdyn design configs/paper_joint1.yaml --vary Kp=0.1:100 --objective crossover   # loop gain [V/rad]\n"
      "  jointdyn design configs/paper_joint1.yaml --vary Kp=0.1:100 --objective crossover --rate 1000\n"
      "  jointdyn fit --data datasets/paper_joint1_step.csv --out fit.yaml\n"
      "  jointdyn design --model fit.yaml --set Jm=0.0002 --vary n=5,10,20,50 --objective crossover\n"
      "  jointdyn design configs/design_arm.yaml --robust workspace\n"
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
  add_analysis_options(sub, &args->analysis);
  add_rate_options(sub, &args->rate);
  add_controller_option(sub, &args->common);
  sub->add_option("--model", args->model, "Start from a fitted model (FIT.yaml from `jointdyn fit --out`)")
      ->check(kExistingFile);
  sub->add_option("--joint", args->joint, "Only this joint of an arm config (base, shoulder, elbow)");
  sub->add_option("--preset", args->preset, "Constraint preset: classic (default) or paper")
      ->check(CLI::IsMember({"paper", "classic"}));
  sub->add_option("--vary", args->vary,
                  "Decision variable NAME=LO:HI (log box) or NAME=V1,V2,... (available values), repeatable; "
                  "NAME: " + model::joint_field_names_text() + ". Replaces the config's bounds for NAME");
  sub->add_option("--objective", args->objective, "peak:paper, peak:kv, peak:band, crossover or bandwidth")
      ->check(CLI::IsMember(design::objective_names()));
  sub->add_option("--min-peak", args->min_peak_dB, "Constraint: peak gain >= this [dB] (paper preset: 20)");
  sub->add_option("--crossover-band", args->crossover_band, "Constraint: gain crossover in LO:HI [rad/s]");
  sub->add_option("--global", args->global, "Global stage: isres (default, GN_ISRES), direct (GN_ORIG_DIRECT_L), none")
      ->check(CLI::IsMember({"isres", "direct", "none"}));
  sub->add_option("--local", args->local, "Local refine: cobyla (default), slsqp, none")
      ->check(CLI::IsMember({"cobyla", "slsqp", "none"}));
  sub->add_option("--seed", args->seed, "Seed for the global stage (default 1)")->check(kNonNegative);
  sub->add_option("--global-evals", args->global_evals, "Global budget in model evaluations (0 = 40 d^2)")
      ->check(kNonNegative);
  sub->add_option("--local-evals", args->local_evals, "Local budget in model evaluations (0 = 100 d)")
      ->check(kNonNegative);
  sub->add_option("--verify-grid", args->verify_grid,
                  "Proof mode: also evaluate an N x N (log) grid over the box and print its best feasible point")
      ->check(kNonNegative);
  add_units_option(sub, &args->units);
  sub->add_option("--range", args->ranges,
                  "Robust design: joint parameter NAME=LO:HI [its SI unit] takes every value in the range and every "
                  "constraint must hold at all of them (the objective is the worst too), repeatable; NAME: " +
                      model::joint_field_names_text() + ". e.g. --range Jl=0.05:0.4 (link inertia, kg m^2)");
  sub->add_option("--robust", args->robust,
                  "Robust design over workspace (an arm config: each joint over its link-inertia range over every "
                  "configuration) and/or fit:K (--model FIT.yaml: the fit's K-sigma box), e.g. --robust workspace or "
                  "--robust fit:2. The report is a certificate: per constraint its worst value and where, and a dense "
                  "check at --check-points random points beside it");
  sub->add_option("--check-points", args->check_points,
                  "Robust design: random points of the independent dense check (default 1000; 0 = none)")
      ->check(kNonNegative);
  sub->add_option("--plot", args->plot,
                  plot_option_help("the objective over the (B, n) box with the feasible boundary and the optimum") +
                      " (*.png: a PNG)");
  sub->callback([args, exit_code]() { *exit_code = run_design(*args); });
}

}  // namespace
JOINTDYN_REGISTER_COMMAND(40, add_design_command);
}  // namespace jointdyn::cli
