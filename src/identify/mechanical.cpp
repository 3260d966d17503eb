// jointdyn/identify/mechanical.cpp: IDIM-LS for gain*u = J q'' + B q' + Fc sign(q') + offset.
#include "identify/mechanical.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/format.hpp"

namespace jointdyn::identify {
namespace {

double sgn(double v) { return v > 0.0 ? 1.0 : v < 0.0 ? -1.0 : 0.0; }

std::string fmt(double v, int sig = 6) { return core::format_g(v, sig); }

// Regressor columns for one sample, in mechanical_param_names order.
void regressor_row(const MechanicalTerms& t, double qd, double qdd, std::vector<double>* row) {
  row->clear();
  row->push_back(qdd);
  if (!t.asymmetric) {
    if (t.viscous) row->push_back(qd);
    if (t.coulomb) row->push_back(sgn(qd));
    if (t.offset) row->push_back(1.0);
  } else {
    const double pos = qd > 0.0 ? 1.0 : 0.0, neg = qd < 0.0 ? 1.0 : 0.0;
    if (t.viscous) row->push_back(qd * pos);
    if (t.coulomb) row->push_back(pos);
    if (t.viscous) row->push_back(qd * neg);
    if (t.coulomb) row->push_back(-neg);
    if (t.offset) row->push_back(1.0);
  }
}

double robust_weight(LossKind k, double u) {
  if (k == LossKind::Huber) return std::abs(u) <= 1.0 ? 1.0 : 1.0 / std::abs(u);
  if (k == LossKind::Cauchy) return 1.0 / (1.0 + u * u);
  return 1.0;
}

double median_abs(const Eigen::VectorXd& r) {
  std::vector<double> a(static_cast<size_t>(r.size()));
  for (Eigen::Index k = 0; k < r.size(); ++k) a[static_cast<size_t>(k)] = std::abs(r(k));
  if (a.empty()) return 0.0;
  std::nth_element(a.begin(), a.begin() + static_cast<std::ptrdiff_t>(a.size() / 2), a.end());
  return a[a.size() / 2];
}

// IRLS from the ordinary solution: rows weighed by the robust loss of the previous pass's
// residuals (scale loss_scale * 1.4826 median |r|), until theta stops moving. Returns the last
// weighted solve (its stddev and sigma are those of the weighted problem).
LeastSquaresResult reweighted_least_squares(const Eigen::MatrixXd& X, const Eigen::VectorXd& y,
                                            const IdimOptions& o, const LeastSquaresResult& start, IdimSummary* r) {
  LeastSquaresResult cur = start;
  Eigen::VectorXd resid = start.residual;
  r->irls_converged = false;
  for (int it = 0; it < o.max_irls_iterations; ++it) {
    const double c = o.loss_scale * 1.4826 * median_abs(resid);
    if (!(c > 0.0)) {  // half the rows fitted exactly: nothing to down-weight
      r->irls_converged = true;
      break;
    }
    Eigen::VectorXd sw(y.size());
    size_t down = 0;
    for (Eigen::Index k = 0; k < y.size(); ++k) {
      const double w = robust_weight(o.loss, resid(k) / c);
      sw(k) = std::sqrt(w);
      if (w < 1.0) ++down;
    }
    LeastSquaresResult next = ordinary_least_squares(sw.asDiagonal() * X, sw.cwiseProduct(y), o.least_squares);
    if (next.status != LeastSquaresStatus::Solved) return next;
    r->irls_iterations = it + 1;
    r->loss_scale_force = c;
    r->downweighted_rows = down;
    const double step = (next.theta - cur.theta).norm();
    cur = std::move(next);
    resid = y - X * cur.theta;
    if (step <= o.irls_tolerance * cur.theta.norm()) {
      r->irls_converged = true;
      break;
    }
  }
  return cur;
}

}  // namespace

const char* to_string(IdimStatus s) {
  switch (s) {
    case IdimStatus::NotRun: return "not_run";
    case IdimStatus::Solved: return "solved";
    case IdimStatus::RankDeficient: return "rank_deficient";
    case IdimStatus::BadRecord: return "bad_record";
  }
  return "?";
}

bool IdimOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!std::isfinite(input_gain) || input_gain == 0.0) return fail("input_gain should be finite and nonzero");
  if (filter_order < 1 || filter_order > 16) return fail("filter_order should be 1..16");
  if (!(cutoff_Hz > 0.0) || !std::isfinite(cutoff_Hz)) return fail("cutoff_Hz should be > 0");
  if (decimation < 1 || decimation > 1000) return fail("decimation should be 1..1000");
  if (edge_samples < 0) return fail("edge_samples should be >= 0");
  if (terms.asymmetric && terms.coulomb && terms.offset)
    return fail("offset with asymmetric Coulomb friction is collinear (Fc_pos [q'>0] - Fc_neg [q'<0] already "
                "holds a constant while moving); drop the offset or the asymmetry");
  if (!(max_dt_deviation > 0.0)) return fail("max_dt_deviation should be > 0");
  if (!(loss_scale > 0.0) || !std::isfinite(loss_scale)) return fail("loss_scale should be > 0");
  if (max_irls_iterations < 1) return fail("max_irls_iterations should be >= 1");
  if (!(irls_tolerance > 0.0)) return fail("irls_tolerance should be > 0");
  return least_squares.IsValid(error);
}

std::vector<std::string> mechanical_param_names(const MechanicalTerms& t) {
  std::vector<std::string> n{"J"};
  if (!t.asymmetric) {
    if (t.viscous) n.push_back("B");
    if (t.coulomb) n.push_back("Fc");
  } else {
    if (t.viscous) n.push_back("B_pos");
    if (t.coulomb) n.push_back("Fc_pos");
    if (t.viscous) n.push_back("B_neg");
    if (t.coulomb) n.push_back("Fc_neg");
  }
  if (t.offset) n.push_back("offset");
  return n;
}

std::string mechanical_param_unit(const std::string& name, bool prismatic) {
  if (name == "J") return prismatic ? "kg" : "kg m^2";
  if (name.rfind("B", 0) == 0) return prismatic ? "N s/m" : "N m s/rad";
  return prismatic ? "N" : "N m";
}

std::string mechanical_param_meaning(const std::string& name, bool prismatic) {
  if (name == "J") return prismatic ? "mass (inertia) M" : "inertia";
  if (name == "B") return "viscous friction";
  if (name == "Fc") return "Coulomb friction";
  if (name == "B_pos") return "viscous friction, q' > 0";
  if (name == "B_neg") return "viscous friction, q' < 0";
  if (name == "Fc_pos") return "Coulomb friction, q' > 0";
  if (name == "Fc_neg") return "Coulomb friction, q' < 0";
  if (name == "offset") return prismatic ? "constant force" : "constant torque";
  return "";
}

std::string mechanical_model_equation(const MechanicalTerms& t) {
  std::string s = "gain * u = J q''";
  if (!t.asymmetric) {
    if (t.viscous) s += " + B q'";
    if (t.coulomb) s += " + Fc sign(q')";
  } else {
    if (t.viscous) s += " + B_pos q' [q'>0] + B_neg q' [q'<0]";
    if (t.coulomb) s += " + Fc_pos [q'>0] - Fc_neg [q'<0]";
  }
  if (t.offset) s += " + offset";
  return s;
}

IdimSignals idim_signals(const MechanicalRecord& rec, const IdimOptions& o, IdimStatus* status, std::string* message) {
  IdimSignals s;
  *status = IdimStatus::Solved;
  const size_t n = rec.t_s.size();
  s.raw_rows = n;
  auto bad = [&](const std::string& m) {
    *status = IdimStatus::BadRecord;
    *message = m;
    return s;
  };
  std::string err;
  if (!o.IsValid(&err)) return bad("invalid options: " + err);
  if (rec.position.size() != n || rec.input.size() != n) return bad("time, position and input differ in length");
  const size_t need = 2 * static_cast<size_t>(o.edge_samples) + 10 * static_cast<size_t>(o.decimation) +
                      6 * static_cast<size_t>(o.filter_order) + 8;
  if (n < need)
    return bad(std::to_string(n) + " samples; the filter, the " + std::to_string(o.edge_samples) +
               " edge samples and decimation by " + std::to_string(o.decimation) + " need at least " +
               std::to_string(need));
  const double dt = (rec.t_s[n - 1] - rec.t_s[0]) / static_cast<double>(n - 1);
  if (!(dt > 0.0)) return bad("time does not increase");
  for (size_t k = 0; k + 1 < n; ++k) {
    const double d = rec.t_s[k + 1] - rec.t_s[k];
    if (!(std::abs(d - dt) <= o.max_dt_deviation * dt))
      return bad("not uniformly sampled: interval " + fmt(d) + " s after sample " + std::to_string(k) +
                 " differs from the mean " + fmt(dt) + " s by more than " + fmt(100 * o.max_dt_deviation, 3) +
                 " %; IDIM-LS needs a uniform rate (resample first)");
  }
  s.sample_rate_Hz = 1.0 / dt;
  if (!(o.cutoff_Hz < 0.5 * s.sample_rate_Hz))
    return bad("filter cutoff " + fmt(o.cutoff_Hz) + " Hz is not below the Nyquist frequency " +
               fmt(0.5 * s.sample_rate_Hz) + " Hz of this record");
  const Sos bw = butterworth_lowpass(o.filter_order, o.cutoff_Hz, s.sample_rate_Hz);
  const std::vector<double> qf = filtfilt(bw, rec.position);
  const std::vector<double> qd = central_difference(qf, dt);
  const std::vector<double> qdd = central_difference(qd, dt);
  const size_t lo = static_cast<size_t>(o.edge_samples), hi = n - static_cast<size_t>(o.edge_samples);
  const size_t m = hi - lo;
  const std::vector<std::string> names = mechanical_param_names(o.terms);
  const size_t p = names.size();
  std::vector<std::vector<double>> cols(p, std::vector<double>(m));
  std::vector<double> force(m), t(m), q(m), v(m), a(m), row;
  for (size_t k = 0; k < m; ++k) {
    regressor_row(o.terms, qd[lo + k], qdd[lo + k], &row);
    for (size_t c = 0; c < p; ++c) cols[c][k] = row[c];
    force[k] = o.input_gain * rec.input[lo + k];
    t[k] = rec.t_s[lo + k];
    q[k] = qf[lo + k];
    v[k] = qd[lo + k];
    a[k] = qdd[lo + k];
  }
  const std::vector<size_t> keep = decimation_indices(m, o.decimation);
  for (size_t k : keep) {
    s.t_s.push_back(t[k]);
    s.position.push_back(q[k]);
  }
  s.velocity = decimate(v, o.decimation);
  s.acceleration = decimate(a, o.decimation);
  s.force = decimate(force, o.decimation);
  s.X.resize(static_cast<Eigen::Index>(keep.size()), static_cast<Eigen::Index>(p));
  for (size_t c = 0; c < p; ++c) {
    const std::vector<double> d = decimate(cols[c], o.decimation);
    for (size_t k = 0; k < d.size(); ++k) s.X(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(c)) = d[k];
  }
  return s;
}

IdimSummary fit_idim(const MechanicalRecord& record, const IdimOptions& o) {
  IdimSummary r;
  r.names = mechanical_param_names(o.terms);
  IdimStatus st;
  r.signals = idim_signals(record, o, &st, &r.message);
  if (st != IdimStatus::Solved) {
    r.status = st;
    return r;
  }
  // Fixed parameters: their columns times the value move to the measured side.
  const size_t p = r.names.size();
  r.is_fixed.assign(p, false);
  std::vector<double> fixed_value(p, 0.0);
  for (const auto& f : o.fixed) {
    size_t i = 0;
    while (i < p && r.names[i] != f.first) ++i;
    if (i == p) {
      r.status = IdimStatus::BadRecord;
      r.message = "cannot fix '" + f.first + "': not a parameter of this model";
      return r;
    }
    r.is_fixed[i] = true;
    fixed_value[i] = f.second;
  }
  std::vector<Eigen::Index> free_cols;
  for (size_t i = 0; i < p; ++i)
    if (!r.is_fixed[i]) free_cols.push_back(static_cast<Eigen::Index>(i));
  const Eigen::Index rows = r.signals.X.rows();
  Eigen::VectorXd y = Eigen::Map<const Eigen::VectorXd>(r.signals.force.data(), rows);
  Eigen::MatrixXd Xf(rows, static_cast<Eigen::Index>(free_cols.size()));
  for (size_t i = 0; i < p; ++i)
    if (r.is_fixed[i]) y -= fixed_value[i] * r.signals.X.col(static_cast<Eigen::Index>(i));
  for (size_t j = 0; j < free_cols.size(); ++j) Xf.col(static_cast<Eigen::Index>(j)) = r.signals.X.col(free_cols[j]);
  LeastSquaresResult ls = ordinary_least_squares(Xf, y, o.least_squares);
  r.rows_used = r.signals.force.size();
  r.condition_number = ls.condition_number;
  r.loss = o.loss;
  if (ls.status == LeastSquaresStatus::Solved && o.loss != LossKind::Squared)
    ls = reweighted_least_squares(Xf, y, o, ls, &r);
  if (ls.status != LeastSquaresStatus::Solved) {
    r.status = ls.status == LeastSquaresStatus::RankDeficient ? IdimStatus::RankDeficient : IdimStatus::BadRecord;
    for (int c : ls.weak_columns) r.weak.push_back(r.names[static_cast<size_t>(free_cols[static_cast<size_t>(c)])]);
    std::string w;
    for (const auto& n : r.weak) w += (w.empty() ? "" : ", ") + n;
    r.message = ls.message + (w.empty() ? "" : "; not identifiable together: " + w) +
                " (does the record move in both directions, with varying speed and acceleration?)";
    return r;
  }
  r.theta = Eigen::Map<const Eigen::VectorXd>(fixed_value.data(), static_cast<Eigen::Index>(p));
  r.stddev = Eigen::VectorXd::Constant(static_cast<Eigen::Index>(p), std::numeric_limits<double>::quiet_NaN());
  for (size_t j = 0; j < free_cols.size(); ++j) {
    r.theta(free_cols[j]) = ls.theta(static_cast<Eigen::Index>(j));
    r.stddev(free_cols[j]) = ls.stddev(static_cast<Eigen::Index>(j));
  }
  r.sigma = ls.sigma;
  r.predicted.resize(r.rows_used);
  const Eigen::VectorXd yhat = r.signals.X * r.theta;
  for (size_t k = 0; k < r.rows_used; ++k) r.predicted[k] = yhat(static_cast<Eigen::Index>(k));
  r.relative_error_pct = relative_error_pct(r.signals.force, r.predicted);
  r.fit_pct = fit_percent(r.signals.force, r.predicted);
  r.status = IdimStatus::Solved;
  r.message = "IDIM-LS solved: " + std::to_string(r.rows_used) + " rows after decimation by " +
              std::to_string(o.decimation) + ", condition number " + fmt(r.condition_number, 4);
  if (o.loss != LossKind::Squared)
    r.message += "; " + std::string(to_string(o.loss)) + " loss by IRLS, " + std::to_string(r.irls_iterations) +
                 " reweighted solve(s)" + (r.irls_converged ? "" : " (iteration limit: not converged)") + ", " +
                 std::to_string(r.downweighted_rows) + " rows down-weighted at scale " + fmt(r.loss_scale_force, 4);
  return r;
}

std::string IdimSummary::BriefReport() const {
  std::string s = method + " " + to_string(status) + ": ";
  if (status != IdimStatus::Solved) return s + message;
  for (size_t i = 0; i < names.size(); ++i)
    s += (i ? ", " : "") + names[i] + " = " + fmt(theta(static_cast<Eigen::Index>(i))) + " +- " +
         fmt(stddev(static_cast<Eigen::Index>(i)), 3);
  return s + "; relative error " + fmt(relative_error_pct, 4) + " %, cond " + fmt(condition_number, 4);
}

IdimPrediction predict_idim(const MechanicalRecord& record, const IdimOptions& o, const Eigen::VectorXd& theta) {
  IdimPrediction r;
  IdimStatus st;
  r.signals = idim_signals(record, o, &st, &r.message);
  if (st != IdimStatus::Solved) {
    r.status = st;
    return r;
  }
  if (theta.size() != r.signals.X.cols()) {
    r.status = IdimStatus::BadRecord;
    r.message = "the model has " + std::to_string(theta.size()) + " parameters; the terms need " +
                std::to_string(r.signals.X.cols());
    return r;
  }
  const Eigen::VectorXd yhat = r.signals.X * theta;
  r.predicted.assign(yhat.data(), yhat.data() + yhat.size());
  r.relative_error_pct = relative_error_pct(r.signals.force, r.predicted);
  r.fit_pct = fit_percent(r.signals.force, r.predicted);
  r.status = IdimStatus::Solved;
  r.message = "predicted " + std::to_string(r.predicted.size()) + " decimated samples";
  return r;
}

ClosedLoopSimulation simulate_closed_loop(const MechanicalTerms& terms, const Eigen::VectorXd& theta, double gain,
                                          const PositionLoop& loop, const std::vector<double>& t_s,
                                          const std::vector<double>& reference, double q0, int substeps,
                                          const std::vector<double>& added_input) {
  ClosedLoopSimulation out;
  const size_t n = t_s.size();
  out.position.resize(n);
  out.velocity.resize(n);
  out.input.resize(n);
  if (n == 0) return out;
  std::vector<double> row;
  // q'' = (gain u - friction(q') - offset) / J, with the regressor's own terms.
  auto accel = [&](double qd, double force) {
    regressor_row(terms, qd, 0.0, &row);
    double f = force;
    for (size_t c = 1; c < row.size(); ++c) f -= theta(static_cast<Eigen::Index>(c)) * row[c];
    return f / theta(0);
  };
  double q = q0, qd = 0.0;
  for (size_t k = 0; k < n; ++k) {
    out.position[k] = q;
    out.velocity[k] = qd;
    const double dt = k + 1 < n ? t_s[k + 1] - t_s[k] : (n > 1 ? t_s[k] - t_s[k - 1] : 0.0);
    const double qd_est = k >= 2 ? (out.position[k] - out.position[k - 2]) / (t_s[k] - t_s[k - 2])
                          : k == 1 ? (out.position[1] - out.position[0]) / (t_s[1] - t_s[0])
                                   : 0.0;
    double u = loop.kp_1_s * loop.kv * (reference[k] - q) - loop.kv * qd_est;
    if (!added_input.empty()) u += added_input[k];
    if (loop.saturation > 0.0) u = std::max(-loop.saturation, std::min(loop.saturation, u));
    out.input[k] = u;
    if (k + 1 == n) break;
    const double F = gain * u, h = dt / substeps;
    for (int s = 0; s < substeps; ++s) {
      const double k1q = qd, k1v = accel(qd, F);
      const double k2q = qd + 0.5 * h * k1v, k2v = accel(k2q, F);
      const double k3q = qd + 0.5 * h * k2v, k3v = accel(k3q, F);
      const double k4q = qd + h * k3v, k4v = accel(k4q, F);
      q += h / 6.0 * (k1q + 2 * k2q + 2 * k3q + k4q);
      qd += h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
    }
  }
  return out;
}

}  // namespace jointdyn::identify
