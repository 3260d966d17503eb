// jointdyn/cli/report.cpp
#include "cli/report.hpp"

#include "io/writers/loop_json.hpp"
#include "io/writers/output.hpp"
#include "model/joint_fields.hpp"

namespace jointdyn::cli {
using io::format_number;

namespace {
// The controller of a joint that is not P (P: nothing, the output as it always was).
bool has_controller(const System& s) { return s.joint && s.joint->controller != model::ControllerKind::P; }
}  // namespace

io::Json loop_json(const System& s, const analysis::LoopReport& r, const io::AnalysisSettings& a) {
  io::Json j = io::loop_json(s.name, s.tf, s.joint.has_value(), r, a);
  if (has_controller(s)) {
    const model::JointParams& p = *s.joint;
    j["controller"] = {{"kind", model::to_string(p.controller)},
                       {"loop_gain_V_per_rad", p.loop_gain_V_per_rad},
                       {"derivative_gain_V_s_per_rad", p.derivative_gain_V_s_per_rad},
                       {"derivative_filter_s", p.derivative_filter_s},
                       {"discretisation", s.tf.discrete() ? "backward Euler" : "continuous"}};
    if (p.controller == model::ControllerKind::PID) j["controller"]["integral_gain_V_per_rad_s"] = p.integral_gain_V_per_rad_s;
  }
  return j;
}

std::string loop_text(const System& s, const analysis::LoopReport& r, const io::AnalysisSettings& a,
                      const units::DisplayUnits& shown) {
  const auto& m = r.margins;
  const units::Quantity fq = units::Quantity::Frequency;
  const std::string fu = std::string(" ") + shown.label(fq);
  // A frequency in the shown unit with its label: "12.5 Hz" (rad/s unless --units says otherwise).
  auto freq = [&](double w_rad_s, int sig) { return format_number(shown.show(fq, w_rad_s), sig) + fu; };
  std::string t;
  t += "joint " + s.name + (s.joint ? std::string(", V -> ") + analysis::to_string(a.output) : std::string()) + "\n";
  if (has_controller(s)) {
    const model::JointParams& p = *s.joint;
    const bool pid = p.controller == model::ControllerKind::PID;
    t += "  controller    " + std::string(model::to_string(p.controller)) + ": C(s) = Kp" + (pid ? " + Ki/s" : "") +
         " + Kd s/(Tf s + 1), Kp = " + format_number(p.loop_gain_V_per_rad, 6) + " V/rad, Kd = " +
         format_number(p.derivative_gain_V_s_per_rad, 6) + " V s/rad" +
         (pid ? ", Ki = " + format_number(p.integral_gain_V_per_rad_s, 6) + " V/(rad s)" : std::string()) +
         ", Tf = " + format_number(p.derivative_filter_s, 6) + " s" +
         (s.tf.discrete() ? "; C(z) by backward Euler, s <- (z - 1)/(z dt)" : "") + "\n";
    t += std::string(s.tf.discrete() ? "  L(z)          = " : "  C(s) G(s)     = ") + format_tf(s.tf) + "\n";
  } else {
    t += std::string(s.tf.discrete() ? "  L(z)          = " : "  G(s)          = ") + format_tf(s.tf) + "\n";
  }
  t += "  gain margin   GM = " + format_number(m.gm_dB, 5) + " dB (ratio " + format_number(m.gm, 5) +
       ") at phase crossover wg = " + freq(m.wg_rad_s, 5) + "\n";
  t += "  phase margin  PM = " + format_number(m.pm_deg, 5) + " deg at gain crossover wp = " + freq(m.wp_rad_s, 5) + "\n";
  if (s.tf.delay_s > 0 && static_cast<int>(m.phase_crossings.size()) >= a.margins.max_delay_crossings)
    t += "  note          the phase crossings of the delay are endless: the list holds the first " +
         std::to_string(a.margins.max_delay_crossings) + " and those beside each gain crossover (" +
         std::to_string(m.phase_crossings.size()) + " in all): |G| passes 1 there, so the GM closest to 0 dB is "
         "among them\n";
  if (m.phase_crossings.size() + m.gain_crossings.size() > 2) {
    t += "  all crossings [" + std::string(shown.label(fq)) + "]:";
    for (const auto& c : m.phase_crossings)
      t += " phase@" + format_number(shown.show(fq, c.w_rad_s), 4) + " (GM " + format_number(c.gm_dB, 4) + " dB)";
    for (const auto& c : m.gain_crossings)
      t += " gain@" + format_number(shown.show(fq, c.w_rad_s), 4) + " (PM " + format_number(c.pm_deg, 4) + " deg)";
    t += "\n";
  }
  t += "  closed loop   " + std::string(m.closed_loop_stable ? "stable" : "UNSTABLE") + " [" + m.stability_method +
       "]; resonant peak " + format_number(r.closed_loop.resonant_peak_dB, 4) + " dB at " +
       freq(r.closed_loop.resonant_w_rad_s, 4) + ", -3 dB bandwidth " + freq(r.closed_loop.bandwidth_rad_s, 4) + "\n";
  t += "  peak gain     " + format_number(r.peak.value_dB, 5) + " dB [" + r.peak.definition + ": " +
       r.peak.description + "]\n";
  t += "  velocity      Kv = lim s L(s) = " + format_number(analysis::velocity_constant(s.tf), 5) +
       " 1/s (what the paper's peak gain ranks by: 20 log10 Kv + 400 dB for a type-1 loop)\n";
  t += "  verdict       paper rule (peak >> 0, both margins exist, PM deg > GM dB): " +
       std::string(analysis::paper_rule(r) ? "pass" : "fail") + "; engineering (GM >= " +
       format_number(a.min_gm_dB, 3) + " dB, PM >= " + format_number(a.min_pm_deg, 3) +
       " deg, stable): " + (analysis::engineering_rule(r, a.min_gm_dB, a.min_pm_deg) ? "pass" : "fail") + "\n";
  return t;
}

}  // namespace jointdyn::cli
