// jointdyn/pipeline/figures.hpp: the figures of a fit, a loop and a design, built once as data
// (io/render/svg_chart.hpp's chart types) and drawn by either renderer: the report's inline SVG
// (io/render/svg_chart.hpp) or gnuplot for --plot (io/render/gnuplot_chart.hpp). Nothing here draws.
#pragma once
#include <string>
#include <vector>

#include "analysis/frequency_response.hpp"
#include "analysis/margins.hpp"
#include "core/display_units.hpp"
#include "identify/arm_fit.hpp"
#include "identify/fit.hpp"
#include "io/render/gnuplot_chart.hpp"
#include "io/render/svg_chart.hpp"
#include "model/drive.hpp"
#include "model/transfer_function.hpp"
#include "pipeline/arm_simulation.hpp"
#include "pipeline/design_map.hpp"
#include "pipeline/validate.hpp"

namespace jointdyn::pipeline {

//! Per record and measured channel: the measured and fitted traces, then the residual (measured -
//! fitted), in shown's units (the axes say which). Chart ids "fit-<record>-<channel>[-residual]".
std::vector<io::LineChart> fit_trace_charts(const identify::FitSummary& s, const std::vector<identify::Measurement>& recs,
                                            const units::DisplayUnits& shown = {});

//! Bode magnitude and phase of an open loop with GM marked at the phase crossover and PM at the gain
//! crossover (m: the loop's margins; bode: its response on a grid). Frequencies (the axis, the
//! marks and their labels) in shown's unit: rad/s, or Hz with `--units Hz`. Used by the report and
//! `jointdyn bode --plot` (two panels per loop). Ids "bode-magnitude-<name>", "bode-phase-<name>".
std::vector<io::LineChart> bode_charts(const std::string& name, const model::TransferFunction& loop,
                                       const analysis::Margins& m,
                                       const std::vector<analysis::FrequencyPoint>& bode,
                                       const units::DisplayUnits& shown = {});

//! A picture for --plot: its title and its panels, top to bottom (io::gnuplot_job draws it).
struct Figure {
  std::string title;
  std::vector<io::ChartPanel> panels;
};

//! `arm --simulate --plot` of steps: per joint (id "arm-step-<joint>", title the joint's name) its
//! position [rad] against time [s]: series "coupled", "independent" (dashed) and "reference".
Figure arm_step_figure(const ArmSimulateResult& r);

//! `arm --workspace --plot`: per joint i whose link inertia M_ii changes, a map of M_ii (links
//! only) over the (up to two) moving joints after it, the others at 0 (or mid-range when 0 is
//! outside their limits), `grid` points per axis: a heat map on linear q axes [rad] over two
//! joints (x the second, y the first), a curve over one. Ids "workspace-M<i+1><i+1>"; titles
//! "M_ii (<joint>) [kg m^2]". No panel (empty panels) when no M_ii changes at all.
Figure workspace_inertia_figure(const io::ArmConfig& cfg, int grid);

//! The design map: a heat map over two variables (feasible region, boundary, optimum), or the
//! objective along one variable (feasible part thick, optimum marked).
io::ChartPanel design_map_figure(const DesignMap& m);

//! A mechanical (IDIM-LS) record: the logged force (gain * u), the model's and their difference.
io::LineChart force_chart(const std::string& title, const std::string& force_unit, const std::vector<double>& t_s,
                          const std::vector<double>& measured, const std::vector<double>& predicted);

//! An arm identification's record (identify::predict_arm): per joint the measured and predicted
//! torque on the rows the fit uses, then the residual. Chart ids "arm-<record>-<joint>[-residual]".
std::vector<io::LineChart> arm_torque_charts(const identify::ArmPrediction& p, const std::vector<std::string>& joints,
                                             size_t record, const std::string& source);

//! A voltage-driven record checked by `jointdyn validate`: per channel the measured trace and the
//! model's simulation.
std::vector<io::LineChart> validation_charts(const VoltageCheck& record);

//! One joint's drive over a task (issue 22 item 6): the motor, its gear ratio and ratings, and the
//! task's operating points (motor current and rotor speed at each instant).
struct DriveTaskData {
  std::string name;
  double gear_ratio = 1.0, R_ohm = 1.0, Kt_Nm_per_A = 0.1;
  double Ke_V_s_per_rad = 0.1;  //!< motor side: the back-EMF per rotor speed (lump().Kb / n)
  model::DriveLimits limits;
  std::vector<double> t_s, current_A, motor_speed_rad_s;
  std::string source = "simulated";  //!< where the operating points come from (the legend says)
};

//! Per joint of a simulated run whose drive has a rating given: its DriveTaskData (coupled run).
std::vector<DriveTaskData> drive_task_data(const ArmSimulateResult& r);

//! The motor's speed-torque plane as motor-sizing tools draw it (id "speed-torque-<joint>"), then
//! the current over the task ("task-current-<joint>"). The plane: x the link-side torque
//! T = n Kt i [N m], y the rotor speed w_m [rad/s, or shown's unit]; the continuous and peak current
//! limits as vertical rules at T = +-n Kt i (labels "continuous current", "peak current"), the
//! supply lines V = +-Vs = R i + Ke w_m as series "supply +Vs" / "supply -Vs" (w_m = (+-Vs - R T / (n
//! Kt)) / Ke, drawn over +-1.2 x the largest torque shown), the rotor speed limit as horizontal
//! rules at +-w_max, the task's operating points (T(t), w_m(t)) as a series (source's label), and
//! the rms point (n Kt i_rms, rms w_m) marked. The current chart: i(t), rules at +-peak and
//! +-continuous, the rms as a dashed series. A rating not given draws nothing. The axes' ranges are
//! fixed to hold every limit line and the task (torque +-1.2 x, speed and current +-1.1 x the largest).
std::vector<io::LineChart> drive_task_charts(const DriveTaskData& d, const units::DisplayUnits& shown = {});

//! `arm --simulate --plot` of a task on an arm with drive data: per joint its position against the
//! reference (coupled run, id "task-position-<joint>"), then, where a rating is given, its
//! drive_task_charts. Empty when no joint has drive data.
std::vector<io::LineChart> arm_task_charts(const ArmSimulateResult& r, const units::DisplayUnits& shown = {});

//! A name as an id: every character but letters and digits becomes '-'.
std::string figure_slug(const std::string& s);

}  // namespace jointdyn::pipeline
