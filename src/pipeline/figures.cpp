// jointdyn/pipeline/figures.cpp: the figures as data; see figures.hpp.
#include "pipeline/figures.hpp"

#include <cctype>
#include <algorithm>
#include <cmath>

#include <tuple>

#include "analysis/arm_workspace.hpp"
#include "model/arm_dynamics.hpp"
#include "model/joint.hpp"
#include "model/joint_fields.hpp"
#include "pipeline/design_json.hpp"

namespace jointdyn::pipeline {
using io::format_number;
namespace {

constexpr const char* kMeasured = "#4c72b0";
constexpr const char* kModel = "#dd8452";
constexpr const char* kResidual = "#c44e52";

std::string unit_of(const std::string& var) {
  const model::JointField* f = model::find_joint_field_by_name(var);
  return f ? f->unit : "";
}
//! " N m s/rad" for B, "" for a unitless variable (the gear ratio n).
std::string with_unit(const std::string& var) { return unit_of(var).empty() ? "" : " " + unit_of(var); }

struct Channel {
  const char* name;
  units::Quantity q;
  const std::vector<double>* y;
  const std::vector<double>* yh;
};

std::vector<Channel> channels_of(const identify::Measurement& m, const identify::RecordFit& r) {
  std::vector<Channel> c;
  using units::Quantity;
  if (m.has_position()) c.push_back({"position", Quantity::Angle, &m.position_rad, &r.position_rad});
  if (m.has_velocity()) c.push_back({"velocity", Quantity::AngularVelocity, &m.velocity_rad_s, &r.velocity_rad_s});
  if (m.has_current()) c.push_back({"current", Quantity::Current, &m.current_A, &r.current_A});
  return c;
}

//! Measured and fitted traces of one channel, then its residual.
void channel_charts(const identify::Measurement& m, const Channel& c, size_t rec, const units::DisplayUnits& shown,
                    std::vector<io::LineChart>* out) {
  const double u = shown.show(c.q, 1.0), ut = shown.show(units::Quantity::Time, 1.0);  // shown = SI * u
  const char* unit = shown.label(c.q);
  auto scaled = [](const std::vector<double>& v, double k) {
    std::vector<double> o(v);
    for (double& x : o) x *= k;
    return o;
  };
  const std::vector<double> t = scaled(m.t_s, ut);
  const std::string id = "fit-" + std::to_string(rec) + "-" + c.name;
  io::LineChart tr;
  tr.id = id;
  tr.title = std::string(c.name) + ": measured and fitted (" + m.source + ")";
  tr.x = {"time", shown.label(units::Quantity::Time)};
  tr.y = {c.name, unit};
  tr.series.push_back({"measured", t, scaled(*c.y, u), kMeasured, 1.2, false});
  tr.series.push_back({"fitted model", t, scaled(*c.yh, u), kModel, 2.2, false});
  out->push_back(tr);
  io::LineChart res;
  res.id = id + "-residual";
  res.title = std::string(c.name) + " residual, measured - fitted";
  res.x = {"time", shown.label(units::Quantity::Time)};
  res.y = {"residual", unit};
  res.height_px = 200;
  std::vector<double> r(m.t_s.size(), std::nan(""));
  for (size_t k = 0; k < r.size() && k < c.y->size() && k < c.yh->size(); ++k) r[k] = u * ((*c.y)[k] - (*c.yh)[k]);
  res.series.push_back({"residual", t, r, kResidual, 1.0, false});
  res.rules.push_back({false, 0.0, "", "#555555"});
  out->push_back(res);
}

}  // namespace

std::string figure_slug(const std::string& s) {
  std::string o;
  for (char c : s) o += std::isalnum(static_cast<unsigned char>(c)) ? c : '-';
  return o;
}

std::vector<io::LineChart> fit_trace_charts(const identify::FitSummary& s, const std::vector<identify::Measurement>& recs,
                                            const units::DisplayUnits& shown) {
  std::vector<io::LineChart> out;
  for (size_t r = 0; r < recs.size() && r < s.records.size(); ++r)
    for (const auto& c : channels_of(recs[r], s.records[r])) channel_charts(recs[r], c, r, shown, &out);
  return out;
}

//! Magnitude and phase charts with the margins marked.
std::vector<io::LineChart> bode_charts(const std::string& name, const model::TransferFunction& loop,
                                     const analysis::Margins& m,
                                     const std::vector<analysis::FrequencyPoint>& bode,
                                     const units::DisplayUnits& shown) {
  const units::Quantity hz = units::Quantity::Frequency;
  const double k = shown.show(hz, 1.0);  // shown frequency = k * w_rad_s
  const std::string wu = std::string(" ") + shown.label(hz);
  io::LineChart mag, ph;
  mag.id = "bode-magnitude-" + figure_slug(name);
  ph.id = "bode-phase-" + figure_slug(name);
  mag.title = "Bode magnitude of joint " + name + "'s open loop";
  ph.title = "Bode phase of joint " + name + "'s open loop";
  mag.x = ph.x = {"frequency", shown.label(hz), true};
  mag.y = {"magnitude", "dB"};
  ph.y = {"phase", "deg"};
  io::ChartSeries sm{"|G(jw)|", {}, {}, "#1f4e99", 2.0, false}, sp{"arg G(jw)", {}, {}, "#1f4e99", 2.0, false};
  for (const auto& p : bode) {
    sm.x.push_back(k * p.w_rad_s), sm.y.push_back(p.magnitude_dB);
    sp.x.push_back(k * p.w_rad_s), sp.y.push_back(p.phase_deg);
  }
  mag.series.push_back(sm);
  ph.series.push_back(sp);
  mag.rules.push_back({false, 0.0, "0 dB", "#555555"});
  const bool has_gm = std::isfinite(m.gm_dB) && std::isfinite(m.wg_rad_s);
  const bool has_pm = std::isfinite(m.pm_deg) && std::isfinite(m.wp_rad_s);
  if (has_gm) {
    const double wg = k * m.wg_rad_s;
    mag.segments.push_back({wg, -m.gm_dB, wg, 0.0, "GM = " + format_number(m.gm_dB, 4) + " dB", "#c0392b"});
    mag.rules.push_back({true, wg, "wg = " + format_number(wg, 4) + wu, "#c0392b"});
    ph.rules.push_back({true, wg, "phase crossover wg", "#c0392b"});
    const auto at = analysis::frequency_response(loop, {m.wg_rad_s});
    ph.points.push_back({wg, at[0].phase_deg, "", "#c0392b"});
  }
  if (has_pm) {
    const double wp = k * m.wp_rad_s;
    const auto at = analysis::frequency_response(loop, {m.wp_rad_s});
    const double phase = at[0].phase_deg, ref = phase - m.pm_deg;
    ph.rules.push_back({false, ref, format_number(ref, 4) + " deg", "#555555"});
    ph.segments.push_back({wp, ref, wp, phase, "PM = " + format_number(m.pm_deg, 4) + " deg", "#1a7f37"});
    ph.rules.push_back({true, wp, "wp = " + format_number(wp, 4) + wu, "#1a7f37"});
    mag.rules.push_back({true, wp, "gain crossover wp", "#1a7f37"});
    mag.points.push_back({wp, 0.0, "", "#1a7f37"});
  }
  return {mag, ph};
}

Figure arm_step_figure(const ArmSimulateResult& r) {
  Figure f;
  f.title = "jointdyn arm --simulate: coupled vs independent joints";
  const analysis::ArmTrajectory& c = r.coupled;
  for (size_t j = 0; j < r.joints.size(); ++j) {
    io::LineChart p;
    p.id = "arm-step-" + figure_slug(r.joints[j].name);
    p.title = r.joints[j].name;
    p.x = {"time", "s"};
    p.y = {"position", "rad"};
    const Eigen::Index col = static_cast<Eigen::Index>(j);
    const Eigen::Index n = std::min<Eigen::Index>(static_cast<Eigen::Index>(c.samples()), c.q_rad.rows());
    std::vector<double> t, q, qi, ref;
    for (Eigen::Index k = 0; k < n; ++k) {
      t.push_back(c.t_s[static_cast<size_t>(k)]);
      q.push_back(c.q_rad(k, col));
      qi.push_back(k < r.independent.q_rad.rows() ? r.independent.q_rad(k, col) : std::nan(""));
      ref.push_back(k < c.q_ref_rad.rows() ? c.q_ref_rad(k, col) : std::nan(""));
    }
    p.series.push_back({"coupled", t, q, "#0000ff", 3.0, false});
    p.series.push_back({"independent", t, qi, "#ff0000", 3.0, true});
    p.series.push_back({"reference", t, ref, "#808080", 1.5, false});
    f.panels.push_back(std::move(p));
  }
  return f;
}

Figure workspace_inertia_figure(const io::ArmConfig& cfg, int grid) {
  const model::ArmDynamics dyn(cfg.arm);
  const auto limits = analysis::joint_limits(cfg.arm);
  std::vector<std::string> names;
  for (const auto* s : cfg.arm.moving()) names.push_back(s->joint_name);
  const int n = dyn.dof();
  Eigen::VectorXd rest(n);
  for (int k = 0; k < n; ++k) {
    const auto& l = limits[static_cast<size_t>(k)];
    rest[k] = (l.min_rad <= 0.0 && l.max_rad >= 0.0) ? 0.0 : 0.5 * (l.min_rad + l.max_rad);
  }
  Figure f;
  f.title = "Link inertia over the workspace: " + cfg.arm.name + " (other joints at 0)";
  const auto q_axis = [&](int k) { return io::ChartAxis{"q " + names[static_cast<size_t>(k)], "rad"}; };
  for (int i = 0; i < n; ++i) {
    std::vector<int> axes;
    for (int k = i + 1; k < n && axes.size() < 2; ++k)
      if (limits[static_cast<size_t>(k)].max_rad > limits[static_cast<size_t>(k)].min_rad) axes.push_back(k);
    if (axes.empty()) continue;
    const auto m = analysis::inertia_map(dyn, limits, i, axes, rest, grid);
    if (m.values_kg_m2.maxCoeff() - m.values_kg_m2.minCoeff() <= 1e-12 * std::abs(m.values_kg_m2.maxCoeff())) continue;
    const std::string ii = std::to_string(i + 1) + std::to_string(i + 1);
    const std::string title = "M_" + ii + " (" + names[static_cast<size_t>(i)] + ") [kg m^2]";
    if (axes.size() == 2) {  // values(r, c) at q[axes[0]] = q0[r], q[axes[1]] = q1[c]: rows along y
      io::HeatMap h;
      h.id = "workspace-M" + ii;
      h.title = title;
      h.x = q_axis(axes[1]);
      h.y = q_axis(axes[0]);
      h.value_label = "M_" + ii + " [kg m^2]";
      h.excluded_label = "";
      h.boundary_label = "";
      h.xs = m.q1_rad, h.ys = m.q0_rad;
      for (Eigen::Index r = 0; r < m.values_kg_m2.rows(); ++r)
        for (Eigen::Index c = 0; c < m.values_kg_m2.cols(); ++c) h.values.push_back(m.values_kg_m2(r, c));
      f.panels.push_back(std::move(h));
    } else {
      io::LineChart c;
      c.id = "workspace-M" + ii;
      c.title = title;
      c.x = q_axis(axes[0]);
      c.y = {"M_" + ii, "kg m^2"};
      std::vector<double> v;
      for (Eigen::Index r = 0; r < m.values_kg_m2.rows(); ++r) v.push_back(m.values_kg_m2(r, 0));
      c.series.push_back({"", m.q0_rad, v, "#1f77b4", 3.0, false});
      f.panels.push_back(std::move(c));
    }
  }
  return f;
}

//! The design map: a heat map over two variables, or the objective along one.
io::ChartPanel design_map_figure(const DesignMap& m) {
  const std::string unit = objective_unit(m.objective_name);
  if (m.two_variables()) {
    io::HeatMap h;
    h.id = "design-map-" + figure_slug(m.joint);
    h.title = "joint " + m.joint + ": " + m.objective_name + " over the (" + m.x_name + ", " + m.y_name + ") box";
    h.x = {m.x_name, unit_of(m.x_name), true};
    h.y = {m.y_name, unit_of(m.y_name), true};
    h.value_label = m.objective_name + " [" + unit + "]";
    h.xs = m.xs, h.ys = m.ys, h.values = m.objective, h.mask = m.feasible;
    for (const auto& b : m.boundary_log10) h.boundary.push_back({std::pow(10.0, b[0]), std::pow(10.0, b[1])});
    h.has_marker = std::isfinite(m.optimum_x) && std::isfinite(m.optimum_y);
    h.marker = {m.optimum_x, m.optimum_y,
                "optimum " + m.x_name + " = " + format_number(m.optimum_x, 4) + with_unit(m.x_name) + ", " + m.y_name +
                    " = " + format_number(m.optimum_y, 4) + with_unit(m.y_name),
                "#d62728"};
    return h;
  }
  io::LineChart c;
  c.id = "design-map-" + figure_slug(m.joint);
  c.title = "joint " + m.joint + ": " + m.objective_name + " against " + m.x_name + " (thick: feasible)";
  c.x = {m.x_name, unit_of(m.x_name), true};
  c.y = {m.objective_name, unit};
  io::ChartSeries all{"objective", m.xs, m.objective, "#9aa0a6", 1.2, false};
  io::ChartSeries ok{"feasible", m.xs, m.objective, "#1f4e99", 4.0, false};
  for (size_t i = 0; i < ok.y.size(); ++i)
    if (i >= m.feasible.size() || !m.feasible[i]) ok.y[i] = std::nan("");
  c.series = {all, ok};
  c.points.push_back({m.optimum_x, m.optimum_objective,
                      "optimum " + m.x_name + " = " + format_number(m.optimum_x, 4) + " " + unit_of(m.x_name), "#d62728"});
  return c;
}


io::LineChart force_chart(const std::string& title, const std::string& force_unit, const std::vector<double>& t_s,
                          const std::vector<double>& measured, const std::vector<double>& predicted) {
  io::LineChart c;
  c.id = "force";
  c.title = title;
  c.x = {"time", "s"};
  c.y = {"force", force_unit};
  std::vector<double> error(t_s.size(), std::nan(""));
  for (size_t k = 0; k < error.size() && k < measured.size() && k < predicted.size(); ++k)
    error[k] = measured[k] - predicted[k];
  c.series.push_back({"measured (gain * u)", t_s, measured, "#1f77b4", 3.0, false});
  c.series.push_back({"model", t_s, predicted, "#d62728", 2.25, true});
  c.series.push_back({"error", t_s, error, "#444444", 1.5, false});
  return c;
}

std::vector<io::LineChart> arm_torque_charts(const identify::ArmPrediction& p, const std::vector<std::string>& joints,
                                             size_t record, const std::string& source) {
  std::vector<io::LineChart> out;
  for (Eigen::Index j = 0; j < p.tau.cols() && j < static_cast<Eigen::Index>(joints.size()); ++j) {
    const std::string& name = joints[static_cast<size_t>(j)];
    std::vector<double> y(p.t_s.size()), yh(p.t_s.size()), r(p.t_s.size());
    for (size_t k = 0; k < p.t_s.size(); ++k) {
      const Eigen::Index i = static_cast<Eigen::Index>(k);
      y[k] = p.tau(i, j), yh[k] = p.tau_hat(i, j), r[k] = y[k] - yh[k];
    }
    io::LineChart c;
    c.id = "arm-" + std::to_string(record) + "-" + figure_slug(name);
    c.title = name + ": measured and predicted torque (" + source + ")";
    c.x = {"time", "s"};
    c.y = {"torque", "N m"};
    c.series.push_back({"measured", p.t_s, y, kMeasured, 1.2, false});
    c.series.push_back({"identified model", p.t_s, yh, kModel, 2.2, false});
    out.push_back(c);
    io::LineChart res;
    res.id = c.id + "-residual";
    res.title = name + " residual, measured - predicted";
    res.x = {"time", "s"};
    res.y = {"residual", "N m"};
    res.height_px = 200;
    res.series.push_back({"residual", p.t_s, r, kResidual, 1.0, false});
    res.rules.push_back({false, 0.0, "", "#555555"});
    out.push_back(res);
  }
  return out;
}

std::vector<io::LineChart> validation_charts(const VoltageCheck& record) {
  std::vector<io::LineChart> out;
  for (const ChannelCheck& ch : record.channels) {
    io::LineChart c;
    c.id = "validate-" + figure_slug(ch.name);
    c.title = ch.name + ": measured and the model (" + record.source + ")";
    c.x = {"time", "s"};
    c.y = {ch.name, ch.unit};
    c.series.push_back({"measured", ch.t_s, ch.measured, kMeasured, 1.5, false});
    c.series.push_back({"model", ch.t_s, ch.simulated, kModel, 3.0, true});
    out.push_back(std::move(c));
  }
  return out;
}

std::vector<DriveTaskData> drive_task_data(const ArmSimulateResult& r) {
  std::vector<DriveTaskData> out;
  const analysis::ArmTrajectory& tr = r.coupled;
  for (size_t j = 0; j < r.drives.size() && j < r.joints.size(); ++j) {
    const analysis::JointServo& s = r.drives[j];
    if (!s.drive.any()) continue;
    DriveTaskData d;
    d.name = r.joints[j].name;
    d.gear_ratio = s.motor.gear_ratio;
    d.R_ohm = s.motor.resistance_ohm;
    d.Kt_Nm_per_A = s.motor.torque_constant_Nm_per_A;
    d.Ke_V_s_per_rad = model::lump(s.motor).Kb / d.gear_ratio;
    d.limits = s.drive;
    d.t_s = tr.t_s;
    const Eigen::Index c = static_cast<Eigen::Index>(j);
    for (Eigen::Index k = 0; k < static_cast<Eigen::Index>(tr.samples()) && k < tr.i_A.rows(); ++k) {
      d.current_A.push_back(tr.i_A(k, c));
      d.motor_speed_rad_s.push_back(d.gear_ratio * tr.qd_rad_s(k, c));
    }
    d.t_s.resize(d.current_A.size());
    out.push_back(std::move(d));
  }
  return out;
}

std::vector<io::LineChart> drive_task_charts(const DriveTaskData& d, const units::DisplayUnits& shown) {
  using units::Quantity;
  const auto given = model::DriveLimits::given;
  const double nKt = d.gear_ratio * d.Kt_Nm_per_A, us = shown.show(Quantity::AngularVelocity, 1.0);
  const double ui = shown.show(Quantity::Current, 1.0);
  const model::DriveLimits& L = d.limits;
  io::LineChart p;
  p.id = "speed-torque-" + figure_slug(d.name);
  p.title = d.name + ": speed-torque plane at n = " + format_number(d.gear_ratio, 4) + " (link-side torque n Kt i)";
  p.x = {"torque n Kt i", "N m"};
  p.y = {"motor speed", shown.label(Quantity::AngularVelocity)};
  p.height_px = 420;
  std::vector<double> T, w;
  double i2 = 0.0, w2 = 0.0, T_max = 0.0;
  for (size_t k = 0; k < d.current_A.size(); ++k) {
    T.push_back(nKt * d.current_A[k]);
    w.push_back(us * d.motor_speed_rad_s[k]);
    T_max = std::max(T_max, std::abs(T.back()));
    if (k > 0) {  // trapezoidal rms over the run
      const double h = d.t_s[k] - d.t_s[k - 1];
      i2 += 0.5 * h * (d.current_A[k] * d.current_A[k] + d.current_A[k - 1] * d.current_A[k - 1]);
      w2 += 0.5 * h * (d.motor_speed_rad_s[k] * d.motor_speed_rad_s[k] + d.motor_speed_rad_s[k - 1] * d.motor_speed_rad_s[k - 1]);
    }
  }
  const double span = d.t_s.size() > 1 ? d.t_s.back() - d.t_s.front() : 0.0;
  const double i_rms = span > 0.0 ? std::sqrt(i2 / span) : 0.0, w_rms = span > 0.0 ? std::sqrt(w2 / span) : 0.0;
  for (const auto& [amps, label, color] : {std::tuple<double, const char*, const char*>{L.continuous_current_A, "continuous current", "#2ca02c"},
                                           {L.peak_current_A, "peak current", "#d62728"}})
    if (given(amps)) {
      T_max = std::max(T_max, nKt * amps);
      p.rules.push_back({true, nKt * amps, std::string(label) + " " + format_number(nKt * amps, 4) + " N m", color});
      p.rules.push_back({true, -nKt * amps, "", color});
    }
  if (given(L.supply_voltage_V) && d.Ke_V_s_per_rad > 0.0) {
    const double Tx = 1.2 * (T_max > 0.0 ? T_max : nKt);
    for (const double V : {L.supply_voltage_V, -L.supply_voltage_V}) {
      const auto speed = [&](double t) { return us * (V - d.R_ohm * t / nKt) / d.Ke_V_s_per_rad; };
      p.series.push_back({std::string("supply ") + (V > 0 ? "+" : "-") + format_number(L.supply_voltage_V, 4) + " V: V = R i + Ke w",
                          {-Tx, Tx}, {speed(-Tx), speed(Tx)}, "#9467bd", 1.5, true});
    }
  }
  double w_max = 0.0;  // the axes hold every limit line and the task (a renderer draws no line off its axes)
  for (double v : w) w_max = std::max(w_max, std::abs(v));
  if (given(L.max_motor_speed_rad_s)) {
    w_max = std::max(w_max, us * L.max_motor_speed_rad_s);
    p.rules.push_back({false, us * L.max_motor_speed_rad_s, "max motor speed", "#8c564b"});
    p.rules.push_back({false, -us * L.max_motor_speed_rad_s, "", "#8c564b"});
  }
  if (T_max > 0.0) p.x.lo = -1.2 * T_max, p.x.hi = 1.2 * T_max;
  if (w_max > 0.0) p.y.lo = -1.1 * w_max, p.y.hi = 1.1 * w_max;
  p.series.push_back({"task (" + d.source + ")", T, w, kMeasured, 1.5, false});
  p.points.push_back({nKt * i_rms, us * w_rms, "rms operating point", "#ff7f0e"});
  io::LineChart c;
  c.id = "task-current-" + figure_slug(d.name);
  c.title = d.name + ": motor current over the task (" + d.source + ")";
  c.x = {"time", "s"};
  c.y = {"current", shown.label(Quantity::Current)};
  std::vector<double> i;
  for (double a : d.current_A) i.push_back(ui * a);
  c.series.push_back({"current", d.t_s, i, kMeasured, 1.5, false});
  if (!d.t_s.empty())
    c.series.push_back({"rms " + format_number(ui * i_rms, 4), {d.t_s.front(), d.t_s.back()}, {ui * i_rms, ui * i_rms}, kModel, 1.2, true});
  double i_max = 0.0;
  for (double a : i) i_max = std::max(i_max, std::abs(a));
  for (const auto& [amps, label, color] : {std::tuple<double, const char*, const char*>{L.continuous_current_A, "continuous", "#2ca02c"},
                                           {L.peak_current_A, "peak", "#d62728"}})
    if (given(amps)) {
      i_max = std::max(i_max, ui * amps);
      c.rules.push_back({false, ui * amps, label, color});
      c.rules.push_back({false, -ui * amps, "", color});
    }
  if (i_max > 0.0) c.y.lo = -1.1 * i_max, c.y.hi = 1.1 * i_max;
  return {p, c};
}

std::vector<io::LineChart> arm_task_charts(const ArmSimulateResult& r, const units::DisplayUnits& shown) {
  const std::vector<DriveTaskData> drives = drive_task_data(r);
  std::vector<io::LineChart> out;
  if (drives.empty()) return out;
  const analysis::ArmTrajectory& tr = r.coupled;
  const double ua = shown.show(units::Quantity::Angle, 1.0);
  for (size_t j = 0; j < r.joints.size(); ++j) {
    io::LineChart c;
    c.id = "task-position-" + figure_slug(r.joints[j].name);
    c.title = r.joints[j].name + ": position over the task (coupled arm, amplifier limits)";
    c.x = {"time", "s"};
    c.y = {"position", shown.label(units::Quantity::Angle)};
    std::vector<double> q, ref;
    const Eigen::Index col = static_cast<Eigen::Index>(j);
    for (Eigen::Index k = 0; k < tr.q_rad.rows() && k < tr.q_ref_rad.rows(); ++k) {
      q.push_back(ua * tr.q_rad(k, col));
      ref.push_back(ua * tr.q_ref_rad(k, col));
    }
    std::vector<double> t(tr.t_s.begin(), tr.t_s.begin() + static_cast<std::ptrdiff_t>(q.size()));
    c.series.push_back({"reference", t, ref, "#777777", 1.2, true});
    c.series.push_back({"coupled", t, q, kMeasured, 1.8, false});
    out.push_back(c);
    for (const auto& d : drives)
      if (d.name == r.joints[j].name)
        for (auto& dc : drive_task_charts(d, shown)) out.push_back(std::move(dc));
  }
  return out;
}

}  // namespace jointdyn::pipeline
