// jointdyn/identify/record_checks.cpp
#include "identify/record_checks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/format.hpp"
#include "model/motor_ranges.hpp"

namespace jointdyn::identify {
namespace {

std::string g4(double v) { return core::format_g(v, 4); }

struct Channel {
  const char* name;
  const char* unit;
  std::vector<double> Measurement::*measured;
  std::vector<double> RecordFit::*fitted;
};
const Channel kChannels[] = {
    {"position", "rad", &Measurement::position_rad, &RecordFit::position_rad},
    {"velocity", "rad/s", &Measurement::velocity_rad_s, &RecordFit::velocity_rad_s},
    {"current", "A", &Measurement::current_A, &RecordFit::current_A},
};

double median_of(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  const size_t h = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(h), v.end());
  const double hi = v[h];
  if (v.size() % 2) return hi;
  return 0.5 * (hi + *std::max_element(v.begin(), v.begin() + static_cast<long>(h)));
}

}  // namespace

std::vector<std::string> RecordScreen::warnings() const {
  std::vector<std::string> w;
  for (const auto& d : dropped) w.push_back(d.text);
  return w;
}

RecordScreen screen_records(const std::vector<Measurement>& records) {
  RecordScreen s;
  for (size_t r = 0; r < records.size(); ++r) {
    const Measurement& m = records[r];
    int outputs = 0, stuck = 0;
    for (const auto& c : kChannels) {
      const std::vector<double>& y = m.*(c.measured);
      if (y.empty()) continue;
      ++outputs;
      const auto [lo, hi] = std::minmax_element(y.begin(), y.end());
      if (*lo != *hi) continue;
      ++stuck;
      ChannelFinding f;
      f.record = r;
      f.source = m.source;
      f.channel = c.name;
      f.value = *lo;
      f.all_zero = *lo == 0.0;
      f.text = m.source + ": " + c.name + (f.all_zero ? " is 0" : " is constant (" + g4(*lo) + " " + c.unit + ")") +
               " in all " + std::to_string(y.size()) + " samples" +
               (f.all_zero ? " (sensor not connected?)" : " (stuck sensor?)") + ": it carries no information";
      s.dropped.push_back(f);
    }
    if (outputs > 0 && stuck == outputs && s.error.empty()) {
      const ChannelFinding& f = s.dropped.back();
      s.error = outputs == 1 ? f.text + ", and it is the record's only output: nothing to fit"
                             : m.source + ": every output channel holds one value in all samples: nothing to fit";
    }
  }
  for (auto& f : s.dropped) f.text += "; dropped from the fit";
  return s;
}

std::vector<Measurement> apply_screen(std::vector<Measurement> records, const RecordScreen& screen) {
  for (const auto& f : screen.dropped) {
    if (f.record >= records.size()) continue;
    for (const auto& c : kChannels)
      if (f.channel == c.name) (records[f.record].*(c.measured)).clear();
  }
  return records;
}

std::vector<OutlierFinding> find_outliers(const std::vector<Measurement>& records, const FitSummary& fit,
                                          double threshold) {
  std::vector<OutlierFinding> out;
  for (size_t r = 0; r < records.size() && r < fit.records.size(); ++r) {
    const Measurement& m = records[r];
    for (const auto& c : kChannels) {
      const std::vector<double>& y = m.*(c.measured);
      const std::vector<double>& yh = fit.records[r].*(c.fitted);
      if (y.empty() || yh.size() != y.size()) continue;
      std::vector<double> res(y.size());
      for (size_t k = 0; k < y.size(); ++k) res[k] = y[k] - yh[k];
      const double med = median_of(res);
      std::vector<double> dev(res.size());
      for (size_t k = 0; k < res.size(); ++k) dev[k] = std::abs(res[k] - med);
      const double sigma = 1.4826 * median_of(dev);
      if (!(sigma > 0) || !std::isfinite(sigma)) continue;
      OutlierFinding f;
      f.source = m.source;
      f.channel = c.name;
      f.samples = y.size();
      f.sigma = sigma;
      for (size_t k = 0; k < dev.size(); ++k) {
        const double z = dev[k] / sigma;
        if (!(z > threshold)) continue;
        ++f.count;
        f.worst_sigmas = std::max(f.worst_sigmas, z);
        if (f.times_s.size() < 5 && k < m.t_s.size()) f.times_s.push_back(m.t_s[k]);
      }
      if (f.count == 0) continue;
      std::string times;
      for (double t : f.times_s) times += (times.empty() ? "" : ", ") + g4(t);
      f.text = m.source + ": " + c.name + ": " + std::to_string(f.count) + " outlier(s) beyond " + g4(threshold) +
               " sigma of the residuals (worst " + g4(f.worst_sigmas) + " sigma, sigma " + g4(sigma) + " " + c.unit +
               ") at t = " + times + (f.count > f.times_s.size() ? ", ..." : "") + " s";
      out.push_back(f);
    }
  }
  return out;
}

}  // namespace jointdyn::identify

namespace jointdyn::identify {
namespace {

double combination(const FitSummary& s, const char* name) {
  for (const auto& c : s.combinations)
    if (c.name == name && c.determined) return c.value;
  return kNaN;
}

double median_dt(const Measurement& m) {
  std::vector<double> dt;
  for (size_t k = 1; k < m.t_s.size(); ++k) dt.push_back(m.t_s[k] - m.t_s[k - 1]);
  return dt.empty() ? kNaN : median_of(dt);
}

double max_abs(const std::vector<double>& v) {
  double a = 0;
  for (double x : v) a = std::max(a, std::abs(x));
  return a;
}

//! The slow time constant: tau1 for real poles, 2 / a1 (the envelope) for complex ones.
double slow_time_constant(const FitSummary& s) {
  const double tau1 = combination(s, "tau1");
  if (std::isfinite(tau1)) return tau1;
  const double a1 = combination(s, "a1");
  return a1 > 0 ? 2.0 / a1 : kNaN;
}

void time_warnings(const std::vector<Measurement>& records, const FitSummary& s, std::vector<std::string>* w) {
  const double tau = slow_time_constant(s);
  const bool ident_RL = s.identifiable[kR] && s.identifiable[kL];
  const double tau_e = ident_RL ? s.params[kL] / s.params[kR] : kNaN;
  const std::string hint = "; if the time column is in ms, say so in a config: `data: {units: {time: ms}}`";
  double longest = 0;
  for (const auto& m : records) {
    if (m.t_s.size() > 1) longest = std::max(longest, m.t_s.back() - m.t_s.front());
    const double dt = median_dt(m);
    if (std::isfinite(tau) && dt >= 0.3 * tau) {
      w->push_back(m.source + ": the sampling interval (" + g4(dt) + " s) is " + g4(dt / tau) +
                   " of the slow time constant the fit found (" + g4(tau) +
                   " s): the samples hardly resolve the dynamics; is the time unit ms? If so, say so in a config: "
                   "`data: {units: {time: ms}}`");
      break;
    }
  }
  if (tau_e > 0.1)
    w->push_back("L/R = " + g4(tau_e) + " s: no DC motor has an electrical time constant above about 0.1 s (they "
                 "have 0.01-100 ms)" + hint);
  else if (std::isfinite(tau) && tau > 100)
    w->push_back("the slow time constant is " + g4(tau) + " s: slower than any motor-driven joint" + hint);
  if (std::isfinite(tau) && longest > 0 && longest < 2 * tau)
    w->push_back("the records last at most " + g4(longest) + " s, less than two slow time constants (tau1 = " +
                 g4(tau) + " s): the slow pole is barely seen, and J and B rest on the transient alone (record "
                 "longer, or hold each step longer)");
}

void parameter_warnings(const std::vector<Measurement>& records, const FitSummary& s, std::vector<std::string>* w) {
  const std::string mA = " (is the current in mA? say so in a config: `data: {units: {current: mA}}`)";
  if (s.identifiable[kR] && s.params[kR] < model::kMinResistanceOhm)
    w->push_back("R = " + g4(s.params[kR]) + " ohm is below any DC motor winding (about 0.01-1000 ohm)" + mA);
  if (s.identifiable[kR] && s.params[kR] > model::kMaxResistanceOhm)
    w->push_back("R = " + g4(s.params[kR]) + " ohm is above any DC motor winding (about 0.01-1000 ohm): are the "
                 "currents 1000x too small (a column in A declared as mA, `data: {units: {current: mA}}`), "
                 "or the voltage in mV?");
  if (s.identifiable[kKt] && (s.params[kKt] < model::kMinTorqueConstantNmPerA || s.params[kKt] > model::kMaxTorqueConstantNmPerA))
    w->push_back("Kt = " + g4(s.params[kKt]) + " N m/A is outside any DC motor (about 1e-4-50 N m/A): check the "
                 "units of time, current, voltage and position");
  for (const auto& m : records) {
    if (!m.has_current()) continue;
    const double i_max = max_abs(m.current_A), v_max = max_abs(m.voltage_V);
    if (i_max > 500) {
      w->push_back(m.source + ": the measured current reaches " + g4(i_max) + " A, beyond joint motors" + mA);
      break;
    }
    if (!(s.identifiable[kR] || s.fixed[kR]) || !(i_max > 0)) continue;
    const double implied = v_max / s.params[kR];
    if (implied > 30 * i_max || implied < i_max / 30) {
      w->push_back(m.source + ": the voltage implies currents up to V/R = " + g4(implied) + " A but the measured " +
                   "ones reach " + g4(i_max) + " A: check the units of current (A, mA) and voltage (V, mV)");
      break;
    }
  }
}

void residual_warnings(const FitSummary& s, std::vector<std::string>* w) {
  for (const auto& c : s.totals) {
    // The residual level leaves outliers out (the rms does not).
    if (c.noise_source != NoiseSource::Residual || !(c.noise_start > 0) || !(c.noise > 3 * c.noise_start)) continue;
    w->push_back(c.channel + " residuals (level " + g4(c.noise) + ") are " + g4(c.noise / c.noise_start) +
                 "x the sample-to-sample noise (" + g4(c.noise_start) + "): they are not white noise; the model "
                 "misses something: a wrongly fixed parameter, friction (--coulomb), an input delay (--estimate-delay 5), a "
                 "voltage offset or dead zone (--voltage-offset, --dead-zone), a saturation?");
  }
}

}  // namespace

std::vector<std::string> plausibility_warnings(const std::vector<Measurement>& records, const FitSummary& fit) {
  std::vector<std::string> w;
  if (fit.status == FitStatus::NotRun || fit.status == FitStatus::NumericalFailure) return w;
  time_warnings(records, fit, &w);
  parameter_warnings(records, fit, &w);
  residual_warnings(fit, &w);
  return w;
}

}  // namespace jointdyn::identify
