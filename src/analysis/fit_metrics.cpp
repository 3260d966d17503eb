// jointdyn/analysis/fit_metrics.cpp
#include "analysis/fit_metrics.hpp"

#include <cassert>
#include <cmath>
#include <limits>

namespace jointdyn::analysis {

FitSums fit_sums(const std::vector<double>& y, const std::vector<double>& yhat) {
  assert(y.size() == yhat.size());
  FitSums s;
  s.samples = y.size();
  if (y.empty()) return s;
  double mean = 0.0;
  for (double v : y) mean += v;
  mean /= static_cast<double>(y.size());
  for (size_t k = 0; k < y.size(); ++k) {
    s.sse += (y[k] - yhat[k]) * (y[k] - yhat[k]);
    s.sst += (y[k] - mean) * (y[k] - mean);
  }
  return s;
}

double fit_percent(double sse, double sst) {
  if (!(sst > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  return 100.0 * (1.0 - std::sqrt(sse / sst));
}

double fit_percent(const std::vector<double>& y, const std::vector<double>& yhat) {
  return fit_percent(fit_sums(y, yhat));
}

}  // namespace jointdyn::analysis
