// jointdyn/analysis/fit_metrics.hpp: how well a simulated or predicted signal matches a measured
// one. Defined once here; identify, validate and the suite report these figures.
#pragma once
#include <cstddef>
#include <vector>

namespace jointdyn::analysis {

//! Sums over the samples of one signal: sse = sum (y - yhat)^2, sst = sum (y - mean(y))^2.
//! Several records can be pooled by adding their sums (each about its own mean).
struct FitSums {
  double sse = 0.0;
  double sst = 0.0;
  size_t samples = 0;
};

//! The sums of one signal (y and yhat of equal length).
FitSums fit_sums(const std::vector<double>& y, const std::vector<double>& yhat);

//! 100 (1 - sqrt(sse / sst)), as MATLAB's compare; NaN when sst is not > 0 (a constant y).
double fit_percent(double sse, double sst);
inline double fit_percent(const FitSums& s) { return fit_percent(s.sse, s.sst); }
//! 100 (1 - ||y - yhat|| / ||y - mean(y)||) (NaN for an empty or constant y).
double fit_percent(const std::vector<double>& y, const std::vector<double>& yhat);

}  // namespace jointdyn::analysis
