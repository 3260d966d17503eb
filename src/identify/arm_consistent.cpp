// jointdyn/identify/arm_consistent.cpp: the nearest physical full set (identify/arm_consistent.hpp).
#include "identify/arm_consistent.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

namespace jointdyn::identify {
namespace {

using Vec10 = Eigen::Matrix<double, 10, 1>;

// u = [a, d1, d2, d3, s12, s13, s23, t1, t2, t3] -> [m, mc, Ixx, Ixy, Ixz, Iyy, Iyz, Izz] (about the origin).
Vec10 link_pi(const Vec10& u) {
  Eigen::Matrix4d U;
  U << std::exp(u[1]), u[4], u[5], u[7],  //
      0.0, std::exp(u[2]), u[6], u[8],    //
      0.0, 0.0, std::exp(u[3]), u[9],     //
      0.0, 0.0, 0.0, 1.0;
  U *= std::exp(u[0]);
  const Eigen::Matrix4d J = U * U.transpose();
  const Eigen::Matrix3d S = J.topLeftCorner<3, 3>();
  const Eigen::Matrix3d I = S.trace() * Eigen::Matrix3d::Identity() - S;
  Vec10 p;
  p << J(3, 3), J(0, 3), J(1, 3), J(2, 3), I(0, 0), I(0, 1), I(0, 2), I(1, 1), I(1, 2), I(2, 2);
  return p;
}

// The inverse, after clamping the pseudo-inertia's eigenvalues to a small positive floor.
Vec10 link_u(const Vec10& p) {
  Eigen::Matrix3d I;
  I << p[4], p[5], p[6], p[5], p[7], p[8], p[6], p[8], p[9];
  Eigen::Matrix4d J = Eigen::Matrix4d::Zero();
  J.topLeftCorner<3, 3>() = 0.5 * I.trace() * Eigen::Matrix3d::Identity() - I;
  J.block<3, 1>(0, 3) = p.segment<3>(1);
  J.block<1, 3>(3, 0) = p.segment<3>(1).transpose();
  J(3, 3) = p[0];
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> es(J);
  Eigen::Vector4d ev = es.eigenvalues();
  const double floor = 1e-6 * std::max(ev.cwiseAbs().maxCoeff(), 1e-6);
  for (int k = 0; k < 4; ++k) ev[k] = std::max(ev[k], floor);
  J = es.eigenvectors() * ev.asDiagonal() * es.eigenvectors().transpose();
  // J = U U' with U upper triangular: reverse the order, take the lower Cholesky factor, reverse back.
  const Eigen::Matrix4d P = Eigen::Matrix4d::Identity().rowwise().reverse();
  const Eigen::Matrix4d L = Eigen::LLT<Eigen::Matrix4d>(P * J * P).matrixL();
  const Eigen::Matrix4d U = P * L * P;
  Vec10 u;
  const double ea = U(3, 3);
  u[0] = std::log(ea);
  u[1] = std::log(U(0, 0) / ea), u[2] = std::log(U(1, 1) / ea), u[3] = std::log(U(2, 2) / ea);
  u[4] = U(0, 1) / ea, u[5] = U(0, 2) / ea, u[6] = U(1, 2) / ea;
  u[7] = U(0, 3) / ea, u[8] = U(1, 3) / ea, u[9] = U(2, 3) / ea;
  return u;
}

// The centre of mass inside a box: t = lo + w (1 + tanh s) / 2 and back (t clamped inside first).
void box_to_t(const CenterOfMassBox& b, Vec10* x) {
  for (int a = 0; a < 3; ++a) (*x)[7 + a] = b.lo[a] + (b.hi[a] - b.lo[a]) * 0.5 * (1.0 + std::tanh((*x)[7 + a]));
}
void t_to_box(const CenterOfMassBox& b, Vec10* x) {
  for (int a = 0; a < 3; ++a) {
    const double w = b.hi[a] - b.lo[a], t = std::clamp((*x)[7 + a], b.lo[a] + 1e-6 * w, b.hi[a] - 1e-6 * w);
    (*x)[7 + a] = std::atanh(2.0 * (t - b.lo[a]) / w - 1.0);
  }
}

struct Mapping {
  int dof = 0, nt = 0;
  model::ArmJointTerms terms;
  const std::vector<CenterOfMassBox>* boxes = nullptr;
  const CenterOfMassBox* box(int l) const {
    return boxes && l < static_cast<int>(boxes->size()) && (*boxes)[static_cast<size_t>(l)].given ? &(*boxes)[static_cast<size_t>(l)] : nullptr;
  }
  Vec10 link(int l, Vec10 x) const {
    if (const CenterOfMassBox* b = box(l)) box_to_t(*b, &x);
    return link_pi(x);
  }
  // Which joint terms are squares (Ia, Fv, Fc >= 0); the offset is free.
  bool squared(int k) const { return !(terms.offset && k == nt - 1); }
  Eigen::VectorXd pi(const Eigen::VectorXd& u) const {
    Eigen::VectorXd p(u.size());
    for (int l = 0; l < dof; ++l) p.segment<10>(10 * l) = link(l, u.segment<10>(10 * l));
    for (int i = 10 * dof; i < u.size(); ++i) p[i] = squared((i - 10 * dof) % nt) ? u[i] * u[i] : u[i];
    return p;
  }
  Eigen::VectorXd u(const Eigen::VectorXd& p) const {
    Eigen::VectorXd v(p.size());
    for (int l = 0; l < dof; ++l) {
      Vec10 x = link_u(p.segment<10>(10 * l));
      if (const CenterOfMassBox* b = box(l)) t_to_box(*b, &x);
      v.segment<10>(10 * l) = x;
    }
    for (int i = 10 * dof; i < p.size(); ++i) v[i] = squared((i - 10 * dof) % nt) ? std::sqrt(std::max(p[i], 0.0)) : p[i];
    return v;
  }
  // d pi / d u (block diagonal; central differences on the links).
  Eigen::MatrixXd jacobian(const Eigen::VectorXd& u) const {
    Eigen::MatrixXd D = Eigen::MatrixXd::Zero(u.size(), u.size());
    for (int l = 0; l < dof; ++l) {
      Vec10 x = u.segment<10>(10 * l);
      for (int k = 0; k < 10; ++k) {
        const double h = 1e-6 * std::max(1.0, std::abs(x[k])), x0 = x[k];
        x[k] = x0 + h;
        const Vec10 up = link(l, x);
        x[k] = x0 - h;
        const Vec10 dn = link(l, x);
        x[k] = x0;
        D.block<10, 1>(10 * l, 10 * l + k) = (up - dn) / (2.0 * h);
      }
    }
    for (int i = 10 * dof; i < u.size(); ++i) D(i, i) = squared((i - 10 * dof) % nt) ? 2.0 * u[i] : 1.0;
    return D;
  }
};

}  // namespace

bool ArmConsistentOptions::IsValid(std::string* error) const {
  if (!(prior_weight > 0.0) || max_iterations < 1 || !(tolerance > 0.0)) {
    if (error) *error = "prior_weight and tolerance should be > 0, max_iterations >= 1";
    return false;
  }
  for (size_t l = 0; l < com_boxes.size(); ++l)
    if (com_boxes[l].given && !(com_boxes[l].lo.array() < com_boxes[l].hi.array()).all()) {
      if (error) *error = "link " + std::to_string(l + 1) + "'s centre-of-mass box: min should be < max on every axis";
      return false;
    }
  return true;
}

ArmConsistentResult consistent_parameters(const model::ArmRegressor& reg, const model::BaseParameters& base,
                                          const ArmFitSummary& fit, const Eigen::VectorXd& prior,
                                          const ArmConsistentOptions& o) {
  ArmConsistentResult out;
  if (std::string err; !o.IsValid(&err)) {
    out.message = err;
    return out;
  }
  if (fit.theta.size() != base.count() || fit.joints.empty() || !(fit.sigma > 0.0)) {
    out.message = "the fit has no solution to start from (" + fit.message + ")";
    return out;
  }
  Eigen::MatrixXd X;
  Eigen::VectorXd y;
  arm_stacked_regressor(reg, base, fit.signals_per_record, &X, &y);
  const Eigen::Index R = X.rows() / std::max(reg.dof(), 1);
  Eigen::VectorXd w = Eigen::VectorXd::Ones(X.rows());
  for (int j = 0; j < reg.dof(); ++j) {
    const double s = fit.joints[static_cast<size_t>(j)].sigma_Nm;
    if (s > 0.0) w.segment(j * R, R).setConstant(1.0 / s);
  }
  const Eigen::MatrixXd A = (w.asDiagonal() * X * base.basis.K) / fit.sigma;  // rows x p
  const Eigen::VectorXd c = (w.asDiagonal() * X * fit.theta) / fit.sigma;
  Mapping map{reg.dof(), reg.terms().count(), reg.terms(), &o.com_boxes};
  const Eigen::VectorXd u0 = map.u(prior);
  const double sl = std::sqrt(o.prior_weight);
  auto residual = [&](const Eigen::VectorXd& u) {
    Eigen::VectorXd r(A.rows() + u.size());
    r << A * map.pi(u) - c, sl * (u - u0);
    return r;
  };
  // Start: the prior, but each joint term that is a base parameter on its own at the fit's value
  // (a square at 0 has no gradient: at least 1e-6).
  Eigen::VectorXd u = u0;
  for (int i = reg.joint_terms_begin(); i < reg.num_parameters(); ++i) {
    const bool sq = map.squared((i - reg.joint_terms_begin()) % map.nt);
    double v = sq ? u0[i] * u0[i] : u0[i];
    for (int b = 0; b < base.count(); ++b)
      if (base.basis.independent[static_cast<size_t>(b)] == i && base.basis.K.row(b).cwiseAbs().sum() == 1.0) v = fit.theta[b];
    u[i] = sq ? std::sqrt(std::max(v, 1e-6)) : v;
  }
  Eigen::VectorXd r = residual(u);
  double cost = r.squaredNorm(), mu = 1e-3;
  bool converged = false;
  for (out.iterations = 0; out.iterations < o.max_iterations && !converged; ++out.iterations) {
    Eigen::MatrixXd J(r.size(), u.size());
    J << A * map.jacobian(u), sl * Eigen::MatrixXd::Identity(u.size(), u.size());
    const Eigen::MatrixXd H = J.transpose() * J;
    const Eigen::VectorXd g = J.transpose() * r;
    bool improved = false;
    for (int tries = 0; tries < 20 && !improved; ++tries) {
      Eigen::MatrixXd Hd = H;
      Hd.diagonal() += mu * (H.diagonal().array() + 1e-12).matrix();
      const Eigen::VectorXd step = Hd.ldlt().solve(-g);
      const Eigen::VectorXd ut = u + step;
      const Eigen::VectorXd rt = residual(ut);
      const double ct = rt.squaredNorm();
      if (std::isfinite(ct) && ct < cost) {
        const double drop = (cost - ct) / cost;
        u = ut, r = rt, cost = ct, mu = std::max(mu / 3.0, 1e-12), improved = true;
        converged = drop < o.tolerance;
      } else {
        mu *= 4.0;
      }
    }
    if (!improved) {  // mu grew 4^20 fold without a lower cost: a minimum to rounding
      converged = true;
      break;
    }
  }
  out.pi = map.pi(u);
  out.base = base.base_of(out.pi);
  const Eigen::VectorXd tau_base = X * fit.theta;
  out.torque_difference_pct = 100.0 * (X * out.base - tau_base).norm() / tau_base.norm();
  out.ok = std::isfinite(out.torque_difference_pct);
  out.converged = converged;
  out.message = !out.ok     ? "the search failed (not finite)"
                : converged ? "solved"
                            : "stopped at the iteration limit (" + std::to_string(o.max_iterations) +
                                  ") with the cost still falling: physical, but not the nearest set";
  return out;
}

}  // namespace jointdyn::identify
