// jointdyn/model/state_space.hpp: x = [q, q', i], one source of truth for the motor equations.
//   J q'' = Kt i - B q' - tau_load          (eq. 20, mechanical)
//   L i'  = V - R i - Kb q'                 (eq. 20, electrical)
// Templated on the scalar so simulate() runs on double and the Ceres residual on Jets.
#pragma once
#include <Eigen/Core>

#include "model/joint.hpp"

namespace jointdyn::model {

template <typename T>
using Mat3 = Eigen::Matrix<T, 3, 3>;
template <typename T>
using Vec3 = Eigen::Matrix<T, 3, 1>;

//! [rad/s^2] link acceleration.
template <typename T>
T omega_dot_rad_s2(const Vec3<T>& x, T tau_load_Nm, const Lumped<T>& p) {
  return (p.Kt * x(2) - p.B * x(1) - tau_load_Nm) / p.J;
}
//! [A/s] current rate.
template <typename T>
T current_dot_A_s(const Vec3<T>& x, T voltage_V, const Lumped<T>& p) {
  return (voltage_V - p.R * x(2) - p.Kb * x(1)) / p.L;
}

//! Continuous A, with input column b (voltage) and load-torque column e.
template <typename T>
struct ContinuousSS {
  Mat3<T> A;
  Vec3<T> b;  //!< d x / d V
  Vec3<T> e;  //!< d x / d tau_load
};

template <typename T>
ContinuousSS<T> state_space(const Lumped<T>& p) {
  ContinuousSS<T> ss;
  const T zero(0), one(1);
  ss.A << zero, one, zero,           //
      zero, -p.B / p.J, p.Kt / p.J,  //
      zero, -p.Kb / p.L, -p.R / p.L;
  ss.b << zero, zero, one / p.L;
  ss.e << zero, -one / p.J, zero;
  return ss;
}

//! exp(M) by scaling and squaring with a degree-12 Taylor polynomial (error < 1e-15 relative
//! once ||M / 2^s||_inf <= 0.5). Works for any scalar with +, *, abs and ordering (Jets too).
template <typename T, int N>
Eigen::Matrix<T, N, N> expm(const Eigen::Matrix<T, N, N>& M) {
  using std::abs;
  T norm(0);
  for (int r = 0; r < N; ++r) {
    T row(0);
    for (int c = 0; c < N; ++c) row += abs(M(r, c));
    if (row > norm) norm = row;
  }
  int s = 0;
  T scale(1);
  while (norm > T(0.5) && s < 64) {
    norm *= T(0.5);
    scale *= T(0.5);
    ++s;
  }
  const Eigen::Matrix<T, N, N> A = M * scale;
  Eigen::Matrix<T, N, N> E = Eigen::Matrix<T, N, N>::Identity();
  Eigen::Matrix<T, N, N> term = Eigen::Matrix<T, N, N>::Identity();
  for (int k = 1; k <= 12; ++k) {
    term = (term * A) / T(k);
    E += term;
  }
  for (int i = 0; i < s; ++i) E = E * E;
  return E;
}

//! Exact zero-order-hold discretization over one step dt: x+ = Ad x + bd V + ed tau_load,
//! from exp([[A, b, e], [0, 0, 0]] dt).
template <typename T>
struct DiscreteSS {
  Mat3<T> Ad;
  Vec3<T> bd;
  Vec3<T> ed;
};

template <typename T>
DiscreteSS<T> discretize_zoh(const ContinuousSS<T>& c, double dt_s) {
  Eigen::Matrix<T, 5, 5> M = Eigen::Matrix<T, 5, 5>::Zero();
  M.template block<3, 3>(0, 0) = c.A * T(dt_s);
  M.template block<3, 1>(0, 3) = c.b * T(dt_s);
  M.template block<3, 1>(0, 4) = c.e * T(dt_s);
  const Eigen::Matrix<T, 5, 5> E = expm<T, 5>(M);
  DiscreteSS<T> d;
  d.Ad = E.template block<3, 3>(0, 0);
  d.bd = E.template block<3, 1>(0, 3);
  d.ed = E.template block<3, 1>(0, 4);
  return d;
}

}  // namespace jointdyn::model
