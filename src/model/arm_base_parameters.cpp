// jointdyn/model/arm_base_parameters.cpp: column bases and the arm's base parameters.
#include "model/arm_base_parameters.hpp"

#include <Eigen/QR>

#include <cmath>
#include <cstdio>
#include <random>

namespace jointdyn::model {

bool BaseParameterOptions::IsValid(std::string* error) const {
  auto fail = [&](const char* m) {
    if (error) *error = m;
    return false;
  };
  if (states < 0) return fail("states should be >= 0 (0: automatic)");
  if (!(max_velocity_rad_s > 0.0) || !(max_acceleration_rad_s2 > 0.0))
    return fail("max_velocity_rad_s and max_acceleration_rad_s2 should be > 0");
  if (!(tolerance > 0.0 && tolerance < 1.0)) return fail("tolerance should be in (0, 1)");
  if (!(coefficient_tolerance >= 0.0)) return fail("coefficient_tolerance should be >= 0");
  return true;
}

ColumnBasis column_basis(const Eigen::MatrixXd& X, double tol, double coef_tol) {
  const Eigen::Index p = X.cols();
  ColumnBasis b;
  Eigen::VectorXd norms = X.colwise().norm().transpose();
  const double big = norms.size() ? norms.maxCoeff() : 0.0;
  Eigen::MatrixXd Xs = X;
  for (Eigen::Index k = 0; k < p; ++k) {
    if (norms[k] > 1e-10 * big && norms[k] > 0.0) Xs.col(k) /= norms[k];
    else Xs.col(k).setZero(), norms[k] = 0.0;
  }
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(Xs);
  qr.setThreshold(tol);
  b.pivoted_rank = static_cast<int>(qr.rank());
  // Greedy selection in column order: modified Gram-Schmidt, twice for orthogonality.
  Eigen::MatrixXd Q(Xs.rows(), 0);
  for (Eigen::Index k = 0; k < p; ++k) {
    if (norms[k] == 0.0) {
      b.dependent.push_back(static_cast<int>(k));
      continue;
    }
    Eigen::VectorXd v = Xs.col(k);
    for (int pass = 0; pass < 2; ++pass)
      for (Eigen::Index j = 0; j < Q.cols(); ++j) v -= Q.col(j).dot(v) * Q.col(j);
    const double r = v.norm();
    if (r > tol) {
      Q.conservativeResize(Eigen::NoChange, Q.cols() + 1);
      Q.col(Q.cols() - 1) = v / r;
      b.independent.push_back(static_cast<int>(k));
    } else {
      b.dependent.push_back(static_cast<int>(k));
    }
  }
  b.rank = static_cast<int>(b.independent.size());
  Eigen::MatrixXd XI(X.rows(), b.rank), XD(X.rows(), static_cast<Eigen::Index>(b.dependent.size()));
  for (int i = 0; i < b.rank; ++i) XI.col(i) = X.col(b.independent[static_cast<size_t>(i)]);
  for (size_t i = 0; i < b.dependent.size(); ++i) XD.col(static_cast<Eigen::Index>(i)) = X.col(b.dependent[i]);
  // (no dependent column: nothing to solve for; Eigen's solve of an empty right-hand side binds a
  // reference to its null data, which UBSan reports)
  b.beta = b.rank > 0 && XD.cols() > 0 ? Eigen::MatrixXd(XI.colPivHouseholderQr().solve(XD))
                                       : Eigen::MatrixXd(b.rank, XD.cols());
  // Structural zeros: a coefficient below tolerance relative to the ratio of column scales.
  for (Eigen::Index i = 0; i < b.beta.rows(); ++i)
    for (Eigen::Index j = 0; j < b.beta.cols(); ++j) {
      const double scale = norms[b.dependent[static_cast<size_t>(j)]] / norms[b.independent[static_cast<size_t>(i)]];
      // (a column at rounding level, norm set to 0 above, gets scale 0 and no coefficients)
      if (!(scale > 0.0) || !(std::abs(b.beta(i, j)) > coef_tol * scale)) b.beta(i, j) = 0.0;
    }
  b.K = Eigen::MatrixXd::Zero(b.rank, p);
  for (int i = 0; i < b.rank; ++i) {
    b.K(i, b.independent[static_cast<size_t>(i)]) = 1.0;
    for (size_t j = 0; j < b.dependent.size(); ++j) b.K(i, b.dependent[j]) = b.beta(i, static_cast<Eigen::Index>(j));
  }
  return b;
}

std::string combination_text(const Eigen::VectorXd& k, const std::vector<std::string>& names, double tol) {
  std::string s;
  for (Eigen::Index i = 0; i < k.size(); ++i) {
    const double c = k[i];
    if (!(std::abs(c) > tol)) continue;
    const bool neg = c < 0.0;
    if (s.empty()) s += neg ? "-" : "";
    else s += neg ? " - " : " + ";
    if (std::abs(std::abs(c) - 1.0) > 1e-12) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.6g ", std::abs(c));
      s += buf;
    }
    s += names[static_cast<size_t>(i)];
  }
  return s.empty() ? "0" : s;
}

Eigen::MatrixXd BaseParameters::base_columns(const Eigen::MatrixXd& Y) const {
  Eigen::MatrixXd Yb(Y.rows(), basis.rank);
  for (int i = 0; i < basis.rank; ++i) Yb.col(i) = Y.col(basis.independent[static_cast<size_t>(i)]);
  return Yb;
}

BaseParameters base_parameters(const ArmRegressor& reg, const ArmModel& arm, const BaseParameterOptions& o) {
  const int n = reg.dof(), p = reg.num_parameters();
  const int states = o.states > 0 ? o.states : std::max(100, 5 * p / std::max(n, 1));
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const std::vector<const ArmSegment*> joints = arm.moving();
  Eigen::MatrixXd W(static_cast<Eigen::Index>(states) * n, p);
  Eigen::VectorXd q(n), qd(n), qdd(n);
  for (int s = 0; s < states; ++s) {
    for (int k = 0; k < n; ++k) {
      const ArmSegment* j = k < static_cast<int>(joints.size()) ? joints[static_cast<size_t>(k)] : nullptr;
      const double lo = j ? j->min_rad : -3.14159, hi = j ? j->max_rad : 3.14159;
      q[k] = 0.5 * (lo + hi) + 0.5 * (hi - lo) * u(rng);
      qd[k] = o.max_velocity_rad_s * u(rng);
      qdd[k] = o.max_acceleration_rad_s2 * u(rng);
    }
    reg.compute(q, qd, qdd, W.middleRows(static_cast<Eigen::Index>(s) * n, n));
  }
  BaseParameters b;
  b.full_count = p;
  b.basis = column_basis(W, o.tolerance, o.coefficient_tolerance);
  if (b.basis.rank != b.basis.pivoted_rank) {
    b.status = BaseParameterStatus::RankMismatch;
    b.message = "the ordered selection found " + std::to_string(b.basis.rank) + " base parameters, the pivoted QR " +
                std::to_string(b.basis.pivoted_rank) + " (a tolerance problem)";
  }
  for (int i = 0; i < b.basis.rank; ++i) {
    const int lead = b.basis.independent[static_cast<size_t>(i)];
    b.names.push_back(reg.names()[static_cast<size_t>(lead)]);
    b.units.push_back(reg.unit(lead));
    b.combinations.push_back(combination_text(b.basis.K.row(i).transpose(), reg.names()));
    (lead < reg.joint_terms_begin() ? b.inertial_count : b.joint_term_count) += 1;
  }
  return b;
}

}  // namespace jointdyn::model
