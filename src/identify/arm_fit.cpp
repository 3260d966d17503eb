// jointdyn/identify/arm_fit.cpp: IDIM-WLS of an arm (identify/arm_fit.hpp).
#include "identify/arm_fit.hpp"

#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/format.hpp"
#include "identify/idim.hpp"

namespace jointdyn::identify {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Per-joint residual figures of y - yhat over the blocks of R rows.
std::vector<ArmJointResidual> joint_residuals(const Eigen::VectorXd& y, const Eigen::VectorXd& yhat, int n, Eigen::Index R) {
  std::vector<ArmJointResidual> out(static_cast<size_t>(n));
  for (int j = 0; j < n; ++j) {
    const Eigen::VectorXd yj = y.segment(j * R, R), rj = yj - yhat.segment(j * R, R);
    ArmJointResidual& o = out[static_cast<size_t>(j)];
    o.rms_error_Nm = std::sqrt(rj.squaredNorm() / static_cast<double>(std::max<Eigen::Index>(R, 1)));
    o.max_error_Nm = R ? rj.cwiseAbs().maxCoeff() : kNaN;
    const double spread = (yj.array() - yj.mean()).matrix().norm();
    o.fit_pct = spread > 0.0 ? 100.0 * (1.0 - rj.norm() / spread) : kNaN;
  }
  return out;
}

Eigen::MatrixXd select_columns(const Eigen::MatrixXd& X, const std::vector<int>& cols) {
  Eigen::MatrixXd S(X.rows(), static_cast<Eigen::Index>(cols.size()));
  for (size_t i = 0; i < cols.size(); ++i) S.col(static_cast<Eigen::Index>(i)) = X.col(cols[i]);
  return S;
}

// Least squares on the columns `cols` of X scaled to unit norm; theta and std back in X's units.
LeastSquaresResult scaled_least_squares(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, const std::vector<int>& cols) {
  Eigen::MatrixXd S = select_columns(X, cols);
  const Eigen::VectorXd norms = S.colwise().norm().transpose();
  for (Eigen::Index c = 0; c < S.cols(); ++c) S.col(c) /= norms[c];
  LeastSquaresOptions o;
  o.max_condition = 1e12;
  LeastSquaresResult r = ordinary_least_squares(S, y, o);
  if (r.status == LeastSquaresStatus::Solved) {
    r.theta = r.theta.cwiseQuotient(norms);
    r.stddev = r.stddev.cwiseQuotient(norms);
  }
  return r;
}

// Condition numbers of the weighted base regressor, as is and with unit columns.
void condition_numbers(const Eigen::MatrixXd& Xw, ArmFitSummary* out) {
  Eigen::MatrixXd S = Xw;
  const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(S).singularValues();
  out->condition_number = sv[sv.size() - 1] > 0.0 ? sv[0] / sv[sv.size() - 1] : INFINITY;
  for (Eigen::Index c = 0; c < S.cols(); ++c)
    if (S.col(c).norm() > 0.0) S.col(c).normalize();
  const Eigen::VectorXd ss = Eigen::JacobiSVD<Eigen::MatrixXd>(S).singularValues();
  out->scaled_condition_number = ss[ss.size() - 1] > 0.0 ? ss[0] / ss[ss.size() - 1] : INFINITY;
}

// theta, stddev and the verdict per base parameter from the data's column basis bd and the WLS on
// its independent columns: one with no dependent column leaning on it is identifiable alone, the
// others lead a combination the data determine.
void collect_estimates(const model::ArmRegressor& reg, const model::BaseParameters& base, const model::ColumnBasis& bd,
                       const LeastSquaresResult& wls, ArmFitSummary* out) {
  const int pb = base.count();
  out->theta = Eigen::VectorXd::Zero(pb);
  out->stddev = Eigen::VectorXd::Constant(pb, kNaN);
  out->identifiable.assign(static_cast<size_t>(pb), false);
  for (int i = 0; i < bd.rank; ++i) {
    const int c = bd.independent[static_cast<size_t>(i)];
    out->theta[c] = wls.theta[i];
    const bool alone = bd.beta.cols() == 0 || bd.beta.row(i).cwiseAbs().maxCoeff() == 0.0;
    if (alone) {
      out->stddev[c] = wls.stddev[i];
      out->identifiable[static_cast<size_t>(c)] = true;
      continue;
    }
    ArmDataCombination comb;
    comb.base_text = model::combination_text(bd.K.row(i).transpose(), base.names, 1e-12);
    comb.full_text = model::combination_text((bd.K.row(i) * base.basis.K).transpose(), reg.names(), 1e-12);
    comb.base_coefficients = bd.K.row(i).transpose();
    comb.value = wls.theta[i];
    comb.stddev = wls.stddev[i];
    out->combinations.push_back(comb);
  }
}

// Noise through decimate() (filtfilt: |H|^2 twice, so |H|^4 on the power) fills 0.85 of the
// decimated band. Least squares takes the residual as white over the whole band, so its variance
// per unit band is band_fill = r (2/fs) int_0^fs/2 |H|^4 df of the white noise's at the low
// frequencies where the motion's regressors are: the covariance is divided by it (1 for r = 1).
double band_fill(int r) {
  if (r <= 1) return 1.0;
  const Sos cheb = chebyshev1_lowpass(8, 0.05, 0.8 / r, 2.0);
  const double g = 1.0 / std::abs(frequency_response(cheb, 0.0, 2.0));  // decimate()'s unit DC gain
  const int K = 200 * r;
  double sum = 0.0;
  for (int k = 0; k < K; ++k) {  // midpoints over [0, 1] (fs = 2)
    const double h = g * std::abs(frequency_response(cheb, (k + 0.5) / K, 2.0));
    sum += h * h * h * h;
  }
  return r * sum / K;
}

}  // namespace

const char* to_string(ArmFitStatus s) {
  switch (s) {
    case ArmFitStatus::NotRun: return "not_run";
    case ArmFitStatus::Solved: return "solved";
    case ArmFitStatus::NotIdentifiable: return "not_identifiable";
    case ArmFitStatus::BadRecord: return "bad_record";
  }
  return "?";
}

const char* ArmFitSummary::verdict(int i) const {
  const size_t k = static_cast<size_t>(i);
  if (k >= identifiable.size() || !identifiable[k]) return "not identifiable";
  return k < poorly_determined.size() && poorly_determined[k] ? "poorly determined" : "identifiable";
}

bool ArmFitOptions::IsValid(std::string* error) const {
  if (!signals.IsValid(error)) return false;
  if (!(poorly_determined_pct > 0.0)) {
    if (error) *error = "poorly_determined_pct should be > 0";
    return false;
  }
  if (!(identifiability_tolerance > 0.0 && identifiability_tolerance < 1.0)) {
    if (error) *error = "identifiability_tolerance should be in (0, 1)";
    return false;
  }
  return true;
}

std::string ArmFitSummary::BriefReport() const {
  char buf[256];
  std::snprintf(buf, sizeof buf, "IDIM-WLS: %s, %d base parameters, condition number %.4g (scaled %.4g), %zu rows per joint",
                to_string(status), static_cast<int>(theta.size()), condition_number, scaled_condition_number, rows_used);
  return status == ArmFitStatus::BadRecord ? message : std::string(buf);
}

void arm_decimated_regressor(const model::ArmRegressor& reg, const model::BaseParameters& base, const ArmSignals& s,
                             Eigen::MatrixXd* Yb, Eigen::VectorXd* tau) {
  const int n = reg.dof(), pb = base.count();
  const Eigen::Index R = static_cast<Eigen::Index>(s.used.size());
  // The samples inside the edges (arm_signals.hpp step 4): the regressor there, then decimated.
  const Eigen::Index E = s.edge_samples;
  const Eigen::Index L = static_cast<Eigen::Index>(s.t_s.size()) - 2 * E;
  Yb->setZero(static_cast<Eigen::Index>(n) * R, pb);
  tau->resize(static_cast<Eigen::Index>(n) * R);
  if (L <= 0 || R == 0) return;
  // Full-rate base regressor, one column per (joint, base parameter).
  Eigen::MatrixXd F(L, static_cast<Eigen::Index>(n) * pb);
  Eigen::MatrixXd Y(n, reg.num_parameters());
  Eigen::VectorXd q(n), qd(n), qdd(n);
  for (Eigen::Index k = 0; k < L; ++k) {
    q = s.q.row(E + k).transpose(), qd = s.qd.row(E + k).transpose(), qdd = s.qdd.row(E + k).transpose();
    reg.compute(q, qd, qdd, Y);
    for (int j = 0; j < n; ++j)
      for (int b = 0; b < pb; ++b) F(k, j * pb + b) = Y(j, base.basis.independent[static_cast<size_t>(b)]);
  }
  // decimate() keeps decimation_indices(L) of its input: the used rows, shifted by E.
  auto decimated = [&](const Eigen::Ref<const Eigen::VectorXd>& x, auto&& put) {
    std::vector<double> v(x.data(), x.data() + x.size());
    const std::vector<double> d = decimate(v, s.decimation);
    for (Eigen::Index r = 0; r < R && r < static_cast<Eigen::Index>(d.size()); ++r) put(r, d[static_cast<size_t>(r)]);
  };
  for (int j = 0; j < n; ++j) {
    for (int b = 0; b < pb; ++b) {
      const Eigen::Index c = j * pb + b;
      if (F.col(c).cwiseAbs().maxCoeff() == 0.0) continue;  // structurally zero on this joint
      decimated(F.col(c), [&](Eigen::Index r, double v) { (*Yb)(j * R + r, b) = v; });
    }
    decimated(s.tau.col(j).segment(E, L), [&](Eigen::Index r, double v) { (*tau)(j * R + r) = v; });
  }
}

void arm_stacked_regressor(const model::ArmRegressor& reg, const model::BaseParameters& base,
                           const std::vector<ArmSignals>& signals, Eigen::MatrixXd* Yb, Eigen::VectorXd* tau) {
  if (signals.size() == 1) return arm_decimated_regressor(reg, base, signals[0], Yb, tau);
  const int n = reg.dof();
  Eigen::Index total = 0;
  for (const auto& s : signals) total += static_cast<Eigen::Index>(s.used.size());
  Yb->resize(n * total, base.count());
  tau->resize(n * total);
  Eigen::Index offset = 0;
  for (const auto& s : signals) {
    Eigen::MatrixXd X;
    Eigen::VectorXd y;
    arm_decimated_regressor(reg, base, s, &X, &y);
    const Eigen::Index R = static_cast<Eigen::Index>(s.used.size());
    for (int j = 0; j < n; ++j) {
      Yb->middleRows(j * total + offset, R) = X.middleRows(j * R, R);
      tau->segment(j * total + offset, R) = y.segment(j * R, R);
    }
    offset += R;
  }
}

ArmFitSummary fit_arm(const model::ArmRegressor& reg, const model::BaseParameters& base,
                      const std::vector<ArmRecord>& records, const ArmFitOptions& o) {
  ArmFitSummary out;
  for (size_t k = 0; k < records.size(); ++k) {
    ArmSignals s;
    std::string why;
    if (!arm_signals(records[k], o.signals, &s, &why)) {
      out.status = ArmFitStatus::BadRecord;
      out.message = records.size() > 1 ? "record " + std::to_string(k + 1) + ": " + why : why;
      return out;
    }
    out.signals_per_record.push_back(std::move(s));
  }
  if (out.signals_per_record.empty()) {
    out.status = ArmFitStatus::BadRecord;
    out.message = "no record";
    return out;
  }
  out.signals = out.signals_per_record[0];
  const int n = reg.dof(), pb = base.count();
  Eigen::MatrixXd X;
  Eigen::VectorXd y;
  arm_stacked_regressor(reg, base, out.signals_per_record, &X, &y);
  const Eigen::Index R = X.rows() / std::max(n, 1);
  out.rows_used = static_cast<size_t>(R);
  if (X.rows() < pb + 1) {
    out.status = ArmFitStatus::BadRecord;
    out.message = std::to_string(X.rows()) + " rows for " + std::to_string(pb) + " base parameters: the log is too short";
    return out;
  }
  // 1. Ordinary least squares on the columns the data tell apart: each joint's sigma.
  const model::ColumnBasis b0 = model::column_basis(X, o.identifiability_tolerance, 0.01);
  const LeastSquaresResult ols = scaled_least_squares(X, y, b0.independent);
  Eigen::VectorXd w = Eigen::VectorXd::Ones(X.rows());
  out.joints.resize(static_cast<size_t>(n));
  if (ols.status == LeastSquaresStatus::Solved) {
    for (int j = 0; j < n; ++j) {
      int pj = 0;
      for (int c : b0.independent) pj += X.col(c).segment(j * R, R).squaredNorm() > 0.0 ? 1 : 0;
      const double dof_j = static_cast<double>(std::max<Eigen::Index>(R - pj, 1));
      const double sj = std::sqrt(ols.residual.segment(j * R, R).squaredNorm() / dof_j);
      out.joints[static_cast<size_t>(j)].sigma_Nm = sj;
      if (o.weighted && sj > 0.0) w.segment(j * R, R).setConstant(1.0 / sj);
    }
  }
  const Eigen::MatrixXd Xw = w.asDiagonal() * X;
  const Eigen::VectorXd yw = w.cwiseProduct(y);
  condition_numbers(Xw, &out);
  // 2. Identifiability on the weighted columns, then weighted least squares on those kept.
  const model::ColumnBasis bd = model::column_basis(Xw, o.identifiability_tolerance, 0.01);
  const LeastSquaresResult wls = scaled_least_squares(Xw, yw, bd.independent);
  if (wls.status != LeastSquaresStatus::Solved) {
    out.status = ArmFitStatus::NotIdentifiable;
    out.message = std::string("weighted least squares: ") + wls.message;
    return out;
  }
  out.sigma = wls.sigma;
  // The covariance for band-limited residuals (band_fill above), rows weighted by record.
  double fill = 0.0;
  for (const auto& s : out.signals_per_record) fill += band_fill(s.decimation) * static_cast<double>(s.used.size());
  out.band_fill = fill / static_cast<double>(R);
  LeastSquaresResult honest = wls;
  honest.stddev /= std::sqrt(out.band_fill);
  collect_estimates(reg, base, bd, honest, &out);
  out.joints = [&] {
    std::vector<ArmJointResidual> r = joint_residuals(y, X * out.theta, n, R);
    for (int j = 0; j < n; ++j) r[static_cast<size_t>(j)].sigma_Nm = out.joints[static_cast<size_t>(j)].sigma_Nm;
    return r;
  }();
  out.poorly_determined_pct = o.poorly_determined_pct;
  out.relative_std_pct = Eigen::VectorXd::Constant(pb, kNaN);
  out.poorly_determined.assign(static_cast<size_t>(pb), false);
  int poor = 0;
  for (int i = 0; i < pb; ++i) {
    if (!out.identifiable[static_cast<size_t>(i)]) continue;
    const double a = std::abs(out.theta[i]);
    out.relative_std_pct[i] = a > 0.0 ? 100.0 * out.stddev[i] / a : INFINITY;
    if (out.relative_std_pct[i] > o.poorly_determined_pct) out.poorly_determined[static_cast<size_t>(i)] = true, ++poor;
  }
  const int missing = pb - static_cast<int>(std::count(out.identifiable.begin(), out.identifiable.end(), true));
  out.status = missing == 0 ? ArmFitStatus::Solved : ArmFitStatus::NotIdentifiable;
  out.message = missing == 0 ? "solved"
                             : std::to_string(missing) + " of " + std::to_string(pb) +
                                   " base parameters are not identifiable from this log (it excites too little); " +
                                   std::to_string(out.combinations.size()) + " combinations of them are";
  if (poor > 0)
    out.message += "; " + std::to_string(poor) + " identifiable ones poorly determined (relative std above " +
                   core::format_g(o.poorly_determined_pct, 3) + " %)";
  return out;
}

ArmPrediction predict_arm(const model::ArmRegressor& reg, const model::BaseParameters& base, const Eigen::VectorXd& theta,
                          const ArmRecord& record, const ArmSignalOptions& options) {
  ArmPrediction p;
  if (!arm_signals(record, options, &p.signals, &p.message)) return p;
  Eigen::MatrixXd X;
  Eigen::VectorXd y;
  arm_decimated_regressor(reg, base, p.signals, &X, &y);
  const Eigen::Index R = static_cast<Eigen::Index>(p.signals.used.size());
  const int n = reg.dof();
  const Eigen::VectorXd yhat = X * theta;
  p.tau = Eigen::Map<const Eigen::MatrixXd>(y.data(), R, n);
  p.tau_hat = Eigen::Map<const Eigen::MatrixXd>(yhat.data(), R, n);
  for (size_t u : p.signals.used) p.t_s.push_back(p.signals.t_s[u]);
  p.joints = joint_residuals(y, yhat, n, R);
  p.ok = true;
  return p;
}

}  // namespace jointdyn::identify
