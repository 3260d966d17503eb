// jointdyn/model/combinations.hpp: the parameter combinations of the velocity transfer function
//   q'(s) / V(s) = Kt / ((J s + B)(L s + R) + Kb Kt) = (b0) / (s^2 + a1 s + a0)
// that data may determine even when J, B, R, L, Kt, Ke are not. One definition, templated on the
// scalar so identify differentiates it with Jets and the suite scores the truth with doubles.
// Pure math: no I/O, no Ceres.
#pragma once
#include <array>
#include <cmath>
#include <limits>

#include "model/joint.hpp"

namespace jointdyn::model {

//! Index of each combination in the arrays below.
enum CombinationIndex { kB0 = 0, kA1 = 1, kA0 = 2, kDcGain = 3, kTau1 = 4, kTau2 = 5, kNumCombinations = 6 };

//! Name, formula (in the fit's parameter names, Kb = n Ke) and SI unit of a combination.
struct CombinationInfo {
  const char* name;
  const char* formula;
  const char* unit;
};

inline constexpr std::array<CombinationInfo, kNumCombinations> kCombinationTable = {{
    {"b0", "Kt/(J L)", "rad/(V s^3)"},
    {"a1", "R/L + B/J", "1/s"},
    {"a0", "(B R + n Ke Kt)/(J L)", "1/s^2"},
    {"dc_gain", "Kt/(B R + n Ke Kt)", "rad/s/V"},
    {"tau1", "slow time constant -1/p1 of s^2 + a1 s + a0", "s"},
    {"tau2", "fast time constant -1/p2 of s^2 + a1 s + a0", "s"},
}};

//! b0, a1, a0, dc_gain, tau1, tau2 of a lumped plant, in CombinationIndex order. tau1 and tau2
//! (slow and fast time constants, the roots' inverse magnitudes) are NaN for complex poles.
template <typename T>
std::array<T, kNumCombinations> combinations(const Lumped<T>& p) {
  using std::sqrt;
  std::array<T, kNumCombinations> c;
  c[kB0] = p.Kt / (p.J * p.L);
  c[kA1] = p.R / p.L + p.B / p.J;
  c[kA0] = (p.B * p.R + p.Kb * p.Kt) / (p.J * p.L);
  c[kDcGain] = p.Kt / (p.B * p.R + p.Kb * p.Kt);
  const T disc = c[kA1] * c[kA1] - T(4) * c[kA0];
  if (!(disc >= T(0))) {
    c[kTau1] = c[kTau2] = T(std::numeric_limits<double>::quiet_NaN());
    return c;
  }
  const T sq = sqrt(disc);
  // Poles -(a1 -+ sq)/2; the slow one has the smaller magnitude.
  const T p_slow = (c[kA1] - sq) * T(0.5);
  const T p_fast = (c[kA1] + sq) * T(0.5);
  c[kTau1] = T(1) / p_slow;
  c[kTau2] = T(1) / p_fast;
  return c;
}

}  // namespace jointdyn::model
