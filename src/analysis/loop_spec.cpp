// jointdyn/analysis/loop_spec.cpp: the open loop of a LoopSpec (equations in the header).
#include "analysis/loop_spec.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "analysis/closed_loop.hpp"
#include "analysis/peak_gain.hpp"
#include "core/error.hpp"
#include "model/discretize.hpp"

namespace jointdyn::analysis {
namespace {

struct OutputName {
  PlantOutput output;
  const char* word;
};
constexpr OutputName kOutputNames[] = {{PlantOutput::Position, "position"},
                                       {PlantOutput::Velocity, "velocity"},
                                       {PlantOutput::Current, "current"},
                                       {PlantOutput::Actuator, "actuator"}};

std::string num_text(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", v);
  double back = 0.0;
  for (int prec = 6; prec <= 17; ++prec) {  // as io::format_double: the fewest digits (>= 6) that read back
    std::snprintf(b, sizeof b, "%.*g", prec, v);
    if (std::sscanf(b, "%lf", &back) == 1 && back == v) break;
  }
  return b;
}

// The controller's terms that act: Kd only with PD/PID and Kd > 0, Ki only with PID and Ki > 0.
bool has_derivative(const model::JointParams& p) {
  return p.controller != model::ControllerKind::P && p.derivative_gain_V_s_per_rad > 0.0;
}
bool has_integral(const model::JointParams& p) {
  return p.controller == model::ControllerKind::PID && p.integral_gain_V_per_rad_s > 0.0;
}

// a + b and a b as rational functions, leading denominator coefficient scaled to 1.
model::TransferFunction normalized(model::TransferFunction g) {
  g.num = trim(g.num);
  g.den = trim(g.den);
  const double d0 = g.den.front();
  g.num = scale(g.num, 1.0 / d0);
  g.den = scale(g.den, 1.0 / d0);
  return g;
}
model::TransferFunction parallel(const model::TransferFunction& a, const Poly& num, const Poly& den) {
  model::TransferFunction s = a;
  s.num = add(multiply(a.num, den), multiply(num, a.den));
  s.den = multiply(a.den, den);
  return s;
}
model::TransferFunction series(const model::TransferFunction& c, model::TransferFunction g) {
  g.num = multiply(c.num, g.num);
  g.den = multiply(c.den, g.den);
  return normalized(g);
}

// The ZOH equivalent of a continuous loop g at s's rate, after the fast-rate refusal.
model::TransferFunction zoh(const model::TransferFunction& g, const LoopSettings& s) {
  const double dt = s.sample_time_s();
  check_sampling(s, "analysis.delay_s");
  // A rate far above the plant's dynamics puts every pole of the sampled plant within w dt of
  // z = 1: below w dt = 1e-4 the z-domain coefficients no longer hold the plant in double precision
  // (the margins and the stability test drift without warning), so such a rate is refused.
  double w_fast = 0.0;
  for (const Poly* p : {&g.den, &g.num})
    for (const auto& r : roots(*p)) w_fast = std::max(w_fast, std::abs(r));
  if (w_fast > 0.0 && w_fast * dt < 1e-4)
    throw InputError("analysis.sample_rate_hz (--rate)",
                     "sample rate " + num_text(s.sample_rate_hz) + " Hz is too fast for this plant: its fastest pole "
                     "or zero, " + num_text(w_fast) + " rad/s, is " + num_text(w_fast * dt) +
                     " rad per sample (< 1e-4), where the z-domain polynomials lose the plant in double precision; "
                     "use a rate up to " + num_text(w_fast * 1e4) + " Hz, or analyse in continuous time (no --rate)");
  return model::sample_zoh(g, dt);
}

int delay_in_samples(const LoopSettings& s) {
  return static_cast<int>(std::round(s.delay_s / s.sample_time_s())) + s.computation_delay_samples;
}

}  // namespace

const char* to_string(PlantOutput o) {
  for (const auto& n : kOutputNames)
    if (n.output == o) return n.word;
  return "?";
}

bool parse_plant_output(const std::string& w, PlantOutput* out) {
  for (const auto& n : kOutputNames)
    if (w == n.word) {
      *out = n.output;
      return true;
    }
  return false;
}

const std::vector<std::string>& plant_output_names() {
  static const std::vector<std::string> k = [] {
    std::vector<std::string> v;
    for (const auto& n : kOutputNames) v.push_back(n.word);
    return v;
  }();
  return k;
}

model::TransferFunction plant_tf(const model::JointParams& p, PlantOutput output) {
  switch (output) {
    case PlantOutput::Position: return model::voltage_to_position(model::lump(p));
    case PlantOutput::Velocity: return model::voltage_to_velocity(model::lump(p));
    case PlantOutput::Current: return model::voltage_to_current(model::lump(p));
    case PlantOutput::Actuator: return model::actuator_only(p);
  }
  return {};
}

model::TransferFunction controller_tf(const model::JointParams& p) {
  model::TransferFunction c;
  c.num = {p.loop_gain_V_per_rad};
  if (has_derivative(p)) c = parallel(c, {p.derivative_gain_V_s_per_rad, 0.0}, {p.derivative_filter_s, 1.0});
  if (has_integral(p)) c = parallel(c, {p.integral_gain_V_per_rad_s}, {1.0, 0.0});
  return normalized(c);
}

model::TransferFunction controller_tf(const model::JointParams& p, double dt) {
  model::TransferFunction c;
  c.num = {p.loop_gain_V_per_rad};
  const double Kd = p.derivative_gain_V_s_per_rad, Tf = p.derivative_filter_s;
  if (has_derivative(p)) c = parallel(c, {Kd, -Kd}, {Tf + dt, -Tf});
  if (has_integral(p)) c = parallel(c, {p.integral_gain_V_per_rad_s * dt, 0.0}, {1.0, -1.0});
  c = normalized(c);
  c.dt_s = dt;
  return c;
}

model::TransferFunction open_loop(const LoopSpec& spec) {
  const model::JointParams& p = spec.joint;
  const LoopSettings& s = spec.settings;
  const model::TransferFunction g = plant_tf(p, s.output);
  // P: Kp G, then closed as the settings say (the loop jointdyn has always analysed, bit for bit).
  if (!has_derivative(p) && !has_integral(p)) return sampled_loop(model::with_gain(g, p.loop_gain_V_per_rad), s);
  if (!(s.sample_rate_hz > 0.0)) {
    model::TransferFunction l = series(controller_tf(p), g);
    l.delay_s = s.delay_s;
    return l;
  }
  const double dt = s.sample_time_s();
  model::TransferFunction l = series(controller_tf(p, dt), zoh(g, s));
  l.dt_s = dt;
  return model::delay_samples(l, delay_in_samples(s));
}

RankingFigures ranking_figures(const model::TransferFunction& l, const MarginOptions& margins) {
  RankingFigures f;
  f.velocity_constant_per_s = velocity_constant(l);
  f.bandwidth_rad_s = closed_loop_figures(l).bandwidth_rad_s;
  f.crossover_rad_s = stability_margins(l, margins).wp_rad_s;
  return f;
}

void check_sampling(const LoopSettings& s, const std::string& where) {
  if (!(s.sample_rate_hz > 0.0)) return;
  const double dt = s.sample_time_s();
  const double k = s.delay_s / dt;
  if (std::abs(k - std::round(k)) > 1e-9 * std::max(1.0, k))
    throw InputError(where, "'analysis.delay_s' = " + num_text(s.delay_s) + " s is not a whole number of "
                            "samples at sample_rate_hz = " + num_text(s.sample_rate_hz) + " (dt = " +
                            num_text(dt) + " s): with a digital loop give a multiple of dt (z^-k)");
}

model::TransferFunction sampled_loop(model::TransferFunction g, const LoopSettings& s) {
  if (!(s.sample_rate_hz > 0.0)) {
    g.delay_s = s.delay_s;
    return g;
  }
  return model::delay_samples(zoh(g, s), delay_in_samples(s));
}

}  // namespace jointdyn::analysis
