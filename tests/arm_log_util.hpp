// tests/arm_log_util.hpp: synthetic multi-joint logs for the arm identification tests and
// benchmark. The motion is a periodic Fourier series per joint (Swevers et al. 1997),
//   q_j(t) = q0_j + sum_l a_jl / (l wf) sin(l wf t) - b_jl / (l wf) cos(l wf t),
// its q', q'' exact; the torque is KDL's inverse dynamics (model::ArmDynamics, rotors included)
// plus Fv q' + Fc sign(q') + offset and Gaussian noise. What a real logger does is added on
// request: time stamps that jitter uniformly in [0.7, 2.1] ms, about 5 % of the rows repeated
// unchanged while the time goes on, 8.5 ms skipped every 5 s, encoder quantisation.
#pragma once
#include <Eigen/Core>

#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "identify/arm_signals.hpp"
#include "model/arm_dynamics.hpp"

namespace jointdyn::test {

struct ArmLogOptions {
  double duration_s = 20.0;
  double base_frequency_Hz = 0.1;
  int harmonics = 5;
  double amplitude_rad = 0.8;        //!< max |q - q0| per joint
  double noise_Nm = 0.2;             //!< torque noise std, every joint
  double quantum_rad = 2e-5;         //!< encoder step (0: none)
  bool logger_faults = true;         //!< jitter, repeated rows, skipped periods
  double dt_s = 1e-3;                //!< spacing without faults
  unsigned seed = 1;
  std::vector<bool> moving;          //!< empty: all; false: that joint held at q0
  //! The rigid-body torque at (q, q', q''); empty: dyn's inverse dynamics with its rotors (set it to
  //! log another engine's, e.g. MuJoCo's in bench/bm_arm.cpp).
  std::function<void(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd, Eigen::VectorXd& tau)>
      inverse;
};

struct ArmFriction {
  Eigen::VectorXd fv, fc, offset;  //!< per joint [N m s/rad], [N m], [N m]
};

inline identify::ArmRecord synthetic_arm_log(const model::ArmDynamics& dyn, const ArmFriction& fr, const ArmLogOptions& o) {
  const int n = dyn.dof();
  std::mt19937_64 rng(o.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> unif(0.0, 1.0);
  const double wf = 2.0 * 3.14159265358979323846 * o.base_frequency_Hz;
  const auto joints = dyn.arm().moving();
  // Coefficients, then scaled so that max |q - q0| over a period is the amplitude.
  Eigen::MatrixXd a(n, o.harmonics), b(n, o.harmonics);
  Eigen::VectorXd q0(n);
  for (int j = 0; j < n; ++j) {
    q0[j] = 0.5 * (joints[static_cast<size_t>(j)]->min_rad + joints[static_cast<size_t>(j)]->max_rad);
    for (int l = 0; l < o.harmonics; ++l) a(j, l) = gauss(rng), b(j, l) = gauss(rng);
    double peak = 0.0;
    for (int k = 0; k < 2000; ++k) {
      const double t = k / (2000.0 * o.base_frequency_Hz);
      double v = 0.0;
      for (int l = 1; l <= o.harmonics; ++l)
        v += (a(j, l - 1) * std::sin(l * wf * t) - b(j, l - 1) * std::cos(l * wf * t)) / (l * wf);
      peak = std::max(peak, std::abs(v));
    }
    const bool moves = o.moving.empty() || o.moving[static_cast<size_t>(j)];
    const double s = moves ? o.amplitude_rad / peak : 0.0;
    a.row(j) *= s, b.row(j) *= s;
  }
  auto state = [&](double t, Eigen::VectorXd& q, Eigen::VectorXd& qd, Eigen::VectorXd& qdd) {
    q = q0, qd.setZero(n), qdd.setZero(n);
    for (int j = 0; j < n; ++j)
      for (int l = 1; l <= o.harmonics; ++l) {
        const double w = l * wf, s = std::sin(w * t), c = std::cos(w * t);
        q[j] += (a(j, l - 1) * s - b(j, l - 1) * c) / w;
        qd[j] += a(j, l - 1) * c + b(j, l - 1) * s;
        qdd[j] += w * (-a(j, l - 1) * s + b(j, l - 1) * c);
      }
  };
  std::vector<double> ts;
  std::vector<Eigen::VectorXd> qs, taus;
  Eigen::VectorXd q(n), qd(n), qdd(n), tau(n);
  double t = 0.0, next_gap = 5.0;
  while (t <= o.duration_s) {
    const bool repeat = o.logger_faults && !qs.empty() && unif(rng) < 0.05;
    if (repeat) {
      qs.push_back(qs.back());
      taus.push_back(taus.back());
    } else {
      state(t, q, qd, qdd);
      if (o.inverse) o.inverse(q, qd, qdd, tau);
      else dyn.inverse_dynamics(q, qd, qdd, tau, true);
      for (int j = 0; j < n; ++j) {
        tau[j] += fr.fv[j] * qd[j] + fr.fc[j] * (qd[j] > 0 ? 1.0 : qd[j] < 0 ? -1.0 : 0.0) + fr.offset[j] +
                  o.noise_Nm * gauss(rng);
        if (o.quantum_rad > 0.0) q[j] = o.quantum_rad * std::round(q[j] / o.quantum_rad);
      }
      qs.push_back(q);
      taus.push_back(tau);
    }
    ts.push_back(t);
    t += o.logger_faults ? 0.7e-3 + 1.4e-3 * unif(rng) : o.dt_s;
    if (o.logger_faults && t >= next_gap) t += 8.5e-3, next_gap += 5.0;
  }
  identify::ArmRecord r;
  r.t_s = ts;
  r.q_rad.resize(static_cast<Eigen::Index>(ts.size()), n);
  r.tau_Nm.resize(static_cast<Eigen::Index>(ts.size()), n);
  for (size_t k = 0; k < ts.size(); ++k) {
    r.q_rad.row(static_cast<Eigen::Index>(k)) = qs[k].transpose();
    r.tau_Nm.row(static_cast<Eigen::Index>(k)) = taus[k].transpose();
  }
  return r;
}

//! The record as CSV text: header[0] the time column, then per joint its position and its torque
//! column (header.size() == 1 + 2 dof), the time written times time_scale and the positions times
//! q_scale (e.g. 1e3 and 180 / pi for a logger writing ms and degrees).
inline std::string arm_log_csv(const identify::ArmRecord& r, const std::vector<std::string>& header, double time_scale = 1.0,
                               double q_scale = 1.0) {
  std::string csv;
  for (size_t c = 0; c < header.size(); ++c) csv += (c ? "," : "") + header[c];
  csv += "\n";
  char buf[64];
  for (size_t k = 0; k < r.t_s.size(); ++k) {
    const Eigen::Index i = static_cast<Eigen::Index>(k);
    std::snprintf(buf, sizeof buf, "%.12g", r.t_s[k] * time_scale);
    csv += buf;
    for (int j = 0; j < r.dof(); ++j) {
      std::snprintf(buf, sizeof buf, ",%.17g,%.17g", r.q_rad(i, j) * q_scale, r.tau_Nm(i, j));
      csv += buf;
    }
    csv += "\n";
  }
  return csv;
}

}  // namespace jointdyn::test
