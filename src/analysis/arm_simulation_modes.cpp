// jointdyn/analysis/arm_simulation_modes.cpp: the held period's electrical fast modes
// (arm_simulation_modes.hpp), by an eigen-decomposition of the 2n x 2n linearisation.
#include "analysis/arm_simulation_modes.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <vector>

namespace jointdyn::analysis {

ElectricalModes::ElectricalModes(const Eigen::VectorXd& kb_over_L, const Eigen::VectorXd& r_over_L)
    : n_(static_cast<int>(kb_over_L.size())), kb_over_L_(kb_over_L), r_over_L_(r_over_L) {}

bool ElectricalModes::basis(const Eigen::MatrixXd& B, const std::vector<bool>& held) {
  const int N = 2 * n_;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(N, N);
  A.topRightCorner(n_, n_) = B;
  for (int j = 0; j < n_; ++j)
    if (!held[static_cast<size_t>(j)]) {
      A(n_ + j, j) = -kb_over_L_[j];
      A(n_ + j, n_ + j) = -r_over_L_[j];
    }
  ++bases_;
  B_used_ = B;
  held_used_ = held;
  const Eigen::EigenSolver<Eigen::MatrixXd> es(A, true);
  if (es.info() != Eigen::Success) return false;
  const Eigen::MatrixXcd V = es.eigenvectors();
  const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(V);
  // A defective (or nearly) A has no usable basis: check V V^-1 = I before trusting it.
  const Eigen::MatrixXcd W = lu.inverse();
  if (!W.allFinite() || ((V * W) - Eigen::MatrixXcd::Identity(N, N)).cwiseAbs().maxCoeff() > 1e-8) return false;
  const double cut = -kFastFraction * r_over_L_.minCoeff();
  std::vector<int> fast;
  for (int m = 0; m < N; ++m)
    if (es.eigenvalues()[m].real() < cut) fast.push_back(m);
  const int f = static_cast<int>(fast.size());
  Vf_.resize(N, f);
  Wf_.resize(f, N);
  mu_.resize(f);
  for (int c = 0; c < f; ++c) {
    Vf_.col(c) = V.col(fast[static_cast<size_t>(c)]);
    Wf_.row(c) = W.row(fast[static_cast<size_t>(c)]);
    mu_[c] = es.eigenvalues()[fast[static_cast<size_t>(c)]];
  }
  real_ = f > 0 && mu_.imag().cwiseAbs().maxCoeff() == 0.0 && Vf_.imag().cwiseAbs().maxCoeff() == 0.0 &&
          Wf_.imag().cwiseAbs().maxCoeff() == 0.0;
  if (real_) {
    Vr_ = Vf_.real();
    Wr_ = Wf_.real();
    mur_ = mu_.real();
    inv_mur_ = mur_.cwiseInverse();
  }
  return f > 0;
}

bool ElectricalModes::start(const Eigen::MatrixXd& B, const Eigen::VectorXd& f, double negligible,
                            const std::vector<bool>& held) {
  const bool stale = B_used_.size() != B.size() || mu_.size() == 0 || held != held_used_ ||
                     (B - B_used_).cwiseAbs().maxCoeff() > kRefreshRelative * B_used_.cwiseAbs().maxCoeff();
  if (stale && !basis(B, held)) {
    mu_.resize(0);
    return false;
  }
  if (mu_.size() == 0) return false;
  double size = 0.0;  // max |x_f(inf)| of the [q', i] part: the transient's size
  if (real_) {
    dr_ = (Wr_ * f).cwiseProduct(inv_mur_);
    size = (Vr_ * dr_).cwiseAbs().maxCoeff();
  } else {
    d_ = (Wf_ * f.cast<std::complex<double>>()).cwiseQuotient(mu_);
    size = (Vf_ * d_).cwiseAbs().maxCoeff();
  }
  return size > negligible;
}

void ElectricalModes::at(double s, Eigen::VectorXd* x_f, Eigen::VectorXd* x_f_dot) const {
  if (real_) {
    at_real(s, x_f, x_f_dot);
    return;
  }
  const Eigen::Index m = mu_.size();
  e_.resize(m);
  w_.resize(m);
  for (Eigen::Index c = 0; c < m; ++c) e_[c] = std::exp(mu_[c] * s);
  // [q', i] part: sum v_m d_m (e_m - 1); its derivative sum v_m d_m mu_m e_m.
  if (x_f) {
    x_f->resize(3 * n_);
    for (Eigen::Index c = 0; c < m; ++c) w_[c] = d_[c] * (e_[c] - 1.0);
    x_f->tail(2 * n_) = (Vf_ * w_).real();
    for (Eigen::Index c = 0; c < m; ++c) w_[c] = d_[c] * ((e_[c] - 1.0) / mu_[c] - s);
    x_f->head(n_) = (Vf_.topRows(n_) * w_).real();
  }
  if (x_f_dot) {
    x_f_dot->resize(3 * n_);
    for (Eigen::Index c = 0; c < m; ++c) w_[c] = d_[c] * (e_[c] - 1.0);
    x_f_dot->head(n_) = (Vf_.topRows(n_) * w_).real();
    for (Eigen::Index c = 0; c < m; ++c) w_[c] = d_[c] * mu_[c] * e_[c];
    x_f_dot->tail(2 * n_) = (Vf_ * w_).real();
  }
}

void ElectricalModes::at_real(double s, Eigen::VectorXd* x_f, Eigen::VectorXd* x_f_dot) const {
  const Eigen::Index m = mur_.size();
  er_.resize(m);
  wr_.resize(m);
  for (Eigen::Index c = 0; c < m; ++c) er_[c] = std::expm1(mur_[c] * s);  // exp(mu s) - 1
  for (Eigen::Index c = 0; c < m; ++c) wr_[c] = dr_[c] * er_[c];
  zr_.noalias() = Vr_ * wr_;  // the [q', i] part of x_f, and the q part of x_f'
  if (x_f) {
    x_f->resize(3 * n_);
    x_f->tail(2 * n_) = zr_;
    for (Eigen::Index c = 0; c < m; ++c) wr_[c] = dr_[c] * (er_[c] * inv_mur_[c] - s);
    x_f->head(n_).noalias() = Vr_.topRows(n_) * wr_;
  }
  if (x_f_dot) {
    x_f_dot->resize(3 * n_);
    x_f_dot->head(n_) = zr_.head(n_);
    for (Eigen::Index c = 0; c < m; ++c) wr_[c] = dr_[c] * mur_[c] * (er_[c] + 1.0);
    x_f_dot->tail(2 * n_).noalias() = Vr_ * wr_;
  }
}

}  // namespace jointdyn::analysis
