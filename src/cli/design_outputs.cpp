// jointdyn/cli/design_outputs.cpp: the files `jointdyn design` writes (see design_outputs.hpp).
#include "cli/design_outputs.hpp"

#include "io/config/design_config.hpp"
#include "io/render/gnuplot_chart.hpp"
#include "io/render/plot.hpp"
#include "io/text/text.hpp"
#include "pipeline/design_json.hpp"
#include "pipeline/design_map.hpp"
#include "pipeline/figures.hpp"

namespace jointdyn::cli {

bool draw_map(const std::vector<pipeline::JointDesign>& runs, const pipeline::DesignOutcome& o, bool maps, const std::string& path,
              const units::DisplayUnits& shown, io::OutputSet* outputs, std::string* error) {
  std::vector<io::ChartPanel> panels;
  for (const auto& r : runs)
    if (const auto m = maps ? pipeline::design_map(r.problem, r.summary) : std::nullopt)
      panels.push_back(pipeline::design_map_figure(*m));
  if (o.task_run)
    for (const auto& d : pipeline::drive_task_data(*o.task_run))
      for (const auto& r : runs)
        if (r.problem.name == d.name)  // the designed joints only (--joint)
          for (const auto& c : pipeline::drive_task_charts(d, shown)) panels.push_back(c);
  const bool png = path.size() >= 4 && path.substr(path.size() - 4) == ".png";
  return io::draw_plot(io::gnuplot_job(panels, "jointdyn design", png), path, outputs, error);
}

namespace {

//! The `arm --simulate` flags that rerun the certificate's task on the written arm (its rate and
//! feed-forward are in the file): the task, from the same start, over the run's duration.
std::string task_flags(const pipeline::DesignInputs& in, const pipeline::DesignOutcome& out) {
  const pipeline::ArmTaskRequest& t = in.drive.task;
  std::string f;
  if (!t.q0_rad.empty()) {
    f += " --q ";
    for (size_t i = 0; i < t.q0_rad.size(); ++i) f += (i ? "," : "") + io::format_double(t.q0_rad[i]);
  }
  for (const auto& m : t.moves) f += " --move " + m;
  if (!t.profile.empty()) f += " --profile " + t.profile;
  if (!t.trajectory.empty()) f += " --trajectory " + t.trajectory;
  if (out.task_run) f += " --duration " + io::format_double(out.task_run->options.duration_s);
  return f;
}

}  // namespace

//! --out: the designed model as a config (loadable by margins; a rigid-body arm config that `arm
//! --simulate` reads, with the loop it was certified in) or, for *.json, the JSON report.
void write_design(const std::string& o, const pipeline::DesignInputs& in, const pipeline::DesignOutcome& outcome,
                  const std::string& json_text, io::OutputSet* outputs) {
  const pipeline::DesignRun& run = outcome.run;
  if (o.size() >= 5 && o.substr(o.size() - 5) == ".json") {
    outputs->stage(o, json_text);
    return;
  }
  const io::ModelConfig& cfg = in.cfg;
  const io::DesignSettings& ds = in.ds;
  std::vector<model::JointParams> designed = cfg.joints;
  std::vector<std::string> header{"Designed by `jointdyn design` from " + in.source + " (preset " +
                                  ds.constraints.preset + ", objective " + ds.objective + ").",
                                  !in.workspaces ? "Check it with: jointdyn margins " + o
                                  : outcome.task_run
                                      ? "Rerun the certificate's task with: jointdyn arm " + o + " --simulate" +
                                            task_flags(in, outcome)
                                      : "Check it with: jointdyn margins " + o +
                                            " (the worst margins over the workspace) and jointdyn arm " + o +
                                            " --simulate --move JOINT=DELTA_RAD:T_S"};
  for (const auto& r : run.joints) {
    designed[r.joint_index] = r.summary.joint;
    const analysis::RankingFigures f = pipeline::design_ranking(r);  // what to rank designs by (issue 22 item 7)
    header.push_back(r.summary.BriefReport() + "; Kv = " + io::format_number(f.velocity_constant_per_s, 6) +
                     " 1/s, bandwidth = " + io::format_number(f.bandwidth_rad_s, 6) + " rad/s, crossover = " +
                     io::format_number(f.crossover_rad_s, 6) + " rad/s");
  }
  if (in.workspaces) {  // a rigid-body arm: its own file with the designed motor keys
    std::vector<std::string> fields;
    for (const auto& v : ds.variables) fields.push_back(v.name);
    std::vector<model::JointParams> done;
    for (const auto& r : run.joints) done.push_back(designed[r.joint_index]);
    io::DesignedLoop loop;
    loop.sample_rate_hz = cfg.analysis.sample_rate_hz;
    loop.computation_delay_samples = cfg.analysis.computation_delay_samples;
    loop.feedforward = in.drive.feedforward;
    outputs->stage(o, io::designed_arm_config_yaml(cfg.path, o, done, fields, header, loop));
    return;
  }
  outputs->stage(o, io::designed_config_yaml(cfg, designed, header));
}

std::string csv_text(const pipeline::DesignRun& run) {
  std::vector<std::vector<std::string>> csv_rows{{"joint", "status", "objective", "objective_value", "B", "n",
                                                  "evaluations", "gm_db", "pm_deg", "wall_time_s"}};
  for (const auto& r : run.joints) {
    const auto& s = r.summary;
    const model::JointParams& jp = s.x.empty() ? r.problem.joint : s.joint;
    csv_rows.push_back({s.name, design::to_string(s.status), s.objective_name, io::format_double(s.objective),
                        io::format_double(design::get_design_param(jp, "B")), io::format_double(jp.gear_ratio), std::to_string(s.evaluations),
                        io::format_double(s.margins.gm_dB), io::format_double(s.margins.pm_deg), io::format_double(s.wall_time_s)});
  }
  return io::format_csv(csv_rows);
}

}  // namespace jointdyn::cli
