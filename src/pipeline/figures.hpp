// jointdyn/pipeline/figures.hpp: the figures of a fit, a loop and a design, built once as data
// (io/svg_chart.hpp's chart types) and drawn by either renderer: the report's inline SVG
// (io/svg_chart.hpp) or gnuplot for --plot (io/gnuplot_chart.hpp). Nothing here draws.
#pragma once
#include <string>
#include <vector>

#include "analysis/frequency_response.hpp"
#include "analysis/margins.hpp"
#include "core/display_units.hpp"
#include "identify/arm_fit.hpp"
#include "identify/fit.hpp"
#include "io/gnuplot_chart.hpp"
#include "io/svg_chart.hpp"
#include "model/transfer_function.hpp"
#include "pipeline/design_map.hpp"
#include "pipeline/validate.hpp"

namespace jointdyn::pipeline {

//! Per record and measured channel: the measured and fitted traces, then the residual (measured -
//! fitted), in shown's units (the axes say which). Chart ids "fit-<record>-<channel>[-residual]".
std::vector<io::LineChart> fit_trace_charts(const identify::FitSummary& s, const std::vector<identify::Measurement>& recs,
                                            const units::DisplayUnits& shown = {});

//! Bode magnitude and phase of an open loop with GM marked at the phase crossover and PM at the gain
//! crossover (m: the loop's margins; bode: its response on a grid).
std::vector<io::LineChart> bode_charts(const std::string& name, const model::TransferFunction& loop,
                                       const analysis::Margins& m,
                                       const std::vector<analysis::FrequencyPoint>& bode);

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

//! A name as an id: every character but letters and digits becomes '-'.
std::string figure_slug(const std::string& s);

}  // namespace jointdyn::pipeline
