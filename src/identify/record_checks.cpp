// jointdyn/identify/record_checks.cpp
#include "identify/record_checks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace jointdyn::identify {
namespace {

std::string g4(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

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
