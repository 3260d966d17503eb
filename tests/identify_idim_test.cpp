// tests/identify_idim_test.cpp: IDIM-LS building blocks against closed forms, and the mechanical
// fit against known truth (inverse dynamics of an analytic trajectory).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "identify/idim.hpp"
#include "identify/mechanical.hpp"

namespace jointdyn::identify {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Bilinear Butterworth: |H(f)|^2 = 1 / (1 + (tan(pi f/fs) / tan(pi fc/fs))^(2N)).
TEST(IdimFilters, ButterworthMagnitudeMatchesClosedForm) {
  for (int order : {1, 2, 3, 4, 5, 8}) {
    const double fs = 1000.0, fc = 100.0;
    const Sos sos = butterworth_lowpass(order, fc, fs);
    EXPECT_EQ(sos_order(sos), order);
    for (double f : {0.0, 10.0, 50.0, 99.0, 100.0, 150.0, 300.0, 499.0}) {
      const double r = std::tan(kPi * f / fs) / std::tan(kPi * fc / fs);
      const double expect = 1.0 / std::sqrt(1.0 + std::pow(r, 2 * order));
      EXPECT_NEAR(std::abs(frequency_response(sos, f, fs)), expect, 1e-12) << "order " << order << " f " << f;
    }
    EXPECT_NEAR(std::abs(frequency_response(sos, fc, fs)), std::sqrt(0.5), 1e-12);
  }
}

// Butterworth order 4 at 0.2 Nyquist expanded to a transfer function: MATLAB/SciPy butter(4, 0.2)
// b = [0.004824343357716, 0.019297373430865, 0.028946060146297, ...], a(2..5) printed below.
TEST(IdimFilters, ButterworthFourAtPointTwoNyquistMatchesPublishedCoefficients) {
  const Sos sos = butterworth_lowpass(4, 100.0, 1000.0);
  std::vector<double> b{1.0}, a{1.0};
  auto mul = [](const std::vector<double>& p, const std::vector<double>& q) {
    std::vector<double> r(p.size() + q.size() - 1, 0.0);
    for (size_t i = 0; i < p.size(); ++i)
      for (size_t j = 0; j < q.size(); ++j) r[i + j] += p[i] * q[j];
    return r;
  };
  for (const auto& s : sos) {
    b = mul(b, {s.b0, s.b1, s.b2});
    a = mul(a, {1.0, s.a1, s.a2});
  }
  const double b_ref[5] = {0.00482434, 0.01929737, 0.02894606, 0.01929737, 0.00482434};
  const double a_ref[5] = {1.0, -2.36951301, 2.31398841, -1.05466541, 0.18737949};
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(b[static_cast<size_t>(i)], b_ref[i], 1e-8) << "b" << i;
    EXPECT_NEAR(a[static_cast<size_t>(i)], a_ref[i], 1e-8) << "a" << i;
  }
}

// Chebyshev I: |H|^2 = 1 / (1 + eps^2 T_N(r)^2), r = tan(pi f/fs)/tan(pi fe/fs), T_N Chebyshev.
TEST(IdimFilters, ChebyshevMagnitudeMatchesClosedForm) {
  const double ripple = 0.05, eps2 = std::pow(10.0, ripple / 10.0) - 1.0;
  for (int order : {3, 4, 8}) {
    const double fs = 2.0, fe = 0.08;
    const Sos sos = chebyshev1_lowpass(order, ripple, fe, fs);
    for (double f : {0.0, 0.01, 0.04, 0.079, 0.08, 0.1, 0.3, 0.9}) {
      const double r = std::tan(kPi * f / fs) / std::tan(kPi * fe / fs);
      const double T = r <= 1.0 ? std::cos(order * std::acos(r)) : std::cosh(order * std::acosh(r));
      const double expect = 1.0 / std::sqrt(1.0 + eps2 * T * T);
      EXPECT_NEAR(std::abs(frequency_response(sos, f, fs)), expect, 1e-10) << "order " << order << " f " << f;
    }
  }
}

TEST(IdimFilters, FiltfiltKeepsConstantsAndHasZeroPhaseWithSquaredGain) {
  const Sos sos = butterworth_lowpass(4, 100.0, 1000.0);
  const std::vector<double> c(500, 3.25);
  for (double v : filtfilt(sos, c)) EXPECT_NEAR(v, 3.25, 1e-12);
  const double f = 80.0, fs = 1000.0;
  const double g2 = std::norm(frequency_response(sos, f, fs));
  std::vector<double> x(4000);
  for (size_t k = 0; k < x.size(); ++k) x[k] = std::sin(2 * kPi * f * k / fs);
  const auto y = filtfilt(sos, x);
  for (size_t k = 1500; k < 2500; ++k) EXPECT_NEAR(y[k], g2 * x[k], 1e-9) << "k " << k;
  // Odd reflection continues a ramp, so the ends stay on it.
  std::vector<double> ramp(300);
  for (size_t k = 0; k < ramp.size(); ++k) ramp[k] = 0.01 * k;
  const auto yr = filtfilt(sos, ramp);
  EXPECT_NEAR(yr.front(), 0.0, 1e-3);
  EXPECT_NEAR(yr.back(), ramp.back(), 1e-3);
  EXPECT_NEAR(yr[150], ramp[150], 1e-9);
}

TEST(IdimSignals, CentralDifferenceIsExactForQuadratics) {
  const double dt = 0.01;
  std::vector<double> x(50);
  for (size_t k = 0; k < x.size(); ++k) x[k] = 3.0 * (k * dt) * (k * dt) - 2.0 * k * dt + 1.0;
  const auto d = central_difference(x, dt);
  for (size_t k = 1; k + 1 < x.size(); ++k) EXPECT_NEAR(d[k], 6.0 * k * dt - 2.0, 1e-10) << "k " << k;
}

TEST(IdimSignals, DecimationKeepsMatlabsSamples) {
  // MATLAB decimate: nout = ceil(n/r), first (1-based) index r - (r nout - n): the last sample is kept.
  EXPECT_EQ(decimation_indices(25, 10), (std::vector<size_t>{4, 14, 24}));
  EXPECT_EQ(decimation_indices(30, 10), (std::vector<size_t>{9, 19, 29}));
  EXPECT_EQ(decimation_indices(5, 1), (std::vector<size_t>{0, 1, 2, 3, 4}));
  std::vector<double> c(1000, -2.0);
  const auto d = decimate(c, 10);
  ASSERT_EQ(d.size(), 100u);
  for (double v : d) EXPECT_NEAR(v, -2.0, 1e-10);  // unit DC gain
  // A tone well inside the passband (0.8 of the new Nyquist) passes within the 0.05 dB ripple twice.
  std::vector<double> x(5000);
  for (size_t k = 0; k < x.size(); ++k) x[k] = std::sin(2 * kPi * 0.01 * k);
  const auto idx = decimation_indices(x.size(), 10);
  const auto y = decimate(x, 10);
  for (size_t i = 100; i < 400; ++i) EXPECT_NEAR(y[i], x[idx[i]], 0.012) << "i " << i;
}

// y = a + b x: var(b) = s^2 / sum (x - xbar)^2, var(a) = s^2 (1/N + xbar^2 / sum (x - xbar)^2).
TEST(IdimLeastSquares, StandardDeviationsMatchSimpleRegressionFormulas) {
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.3);
  const int n = 200;
  Eigen::MatrixXd X(n, 2);
  Eigen::VectorXd y(n);
  double xbar = 0.0;
  for (int k = 0; k < n; ++k) {
    const double x = 0.05 * k;
    X(k, 0) = 1.0;
    X(k, 1) = x;
    y(k) = 1.5 - 0.7 * x + noise(rng);
    xbar += x / n;
  }
  const auto r = ordinary_least_squares(X, y);
  ASSERT_EQ(r.status, LeastSquaresStatus::Solved) << r.message;
  double sxx = 0.0;
  for (int k = 0; k < n; ++k) sxx += (X(k, 1) - xbar) * (X(k, 1) - xbar);
  const double s2 = r.residual.squaredNorm() / (n - 2);
  EXPECT_NEAR(r.stddev(1), std::sqrt(s2 / sxx), 1e-12);
  EXPECT_NEAR(r.stddev(0), std::sqrt(s2 * (1.0 / n + xbar * xbar / sxx)), 1e-12);
  EXPECT_NEAR(r.theta(0), 1.5, 4 * r.stddev(0));
  EXPECT_NEAR(r.theta(1), -0.7, 4 * r.stddev(1));
  EXPECT_NEAR(r.relative_error_pct, 100.0 * r.residual.norm() / y.norm(), 1e-12);
}

TEST(IdimLeastSquares, ConditionNumberAndRankDeficiency) {
  Eigen::MatrixXd X = Eigen::MatrixXd::Zero(10, 3);
  for (int k = 0; k < 10; ++k) {
    X(k, 0) = 4.0 * ((k % 2) ? 1 : -1);
    X(k, 1) = 1.0 * ((k % 4 < 2) ? 1 : -1);
    X(k, 2) = 2.0 * ((k % 3) ? 1 : -1);
  }
  Eigen::VectorXd y = Eigen::VectorXd::Ones(10);
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(X);
  const auto r = ordinary_least_squares(X, y);
  EXPECT_NEAR(r.condition_number, svd.singularValues()(0) / svd.singularValues()(2), 1e-12);
  X.col(2) = 2.0 * X.col(1);  // collinear
  const auto d = ordinary_least_squares(X, y);
  EXPECT_EQ(d.status, LeastSquaresStatus::RankDeficient);
  EXPECT_EQ(d.weak_columns, (std::vector<int>{1, 2}));
  EXPECT_EQ(ordinary_least_squares(X.topRows(3), y.head(3)).status, LeastSquaresStatus::TooFewRows);
}

// Inverse dynamics of an analytic trajectory gives the force exactly, so the fit must return the
// truth up to what filtering and differencing change (tiny at 100 Hz on a 0.5-2 Hz motion).
MechanicalRecord analytic_record(const std::vector<double>& truth, bool asymmetric, double gain) {
  MechanicalRecord r;
  const double fs = 1000.0;
  for (int k = 0; k < 20000; ++k) {
    const double t = k / fs;
    const double w1 = 2 * kPi * 0.5, w2 = 2 * kPi * 1.7;
    const double q = 0.1 * std::sin(w1 * t) + 0.02 * std::sin(w2 * t + 0.3);
    const double qd = 0.1 * w1 * std::cos(w1 * t) + 0.02 * w2 * std::cos(w2 * t + 0.3);
    const double qdd = -0.1 * w1 * w1 * std::sin(w1 * t) - 0.02 * w2 * w2 * std::sin(w2 * t + 0.3);
    double F;
    if (!asymmetric) {
      F = truth[0] * qdd + truth[1] * qd + truth[2] * (qd > 0 ? 1 : qd < 0 ? -1 : 0) + truth[3];
    } else {
      F = truth[0] * qdd + (qd > 0 ? truth[1] * qd + truth[2] : 0.0) + (qd < 0 ? truth[3] * qd - truth[4] : 0.0);
    }
    r.t_s.push_back(t);
    r.position.push_back(q);
    r.input.push_back(F / gain);
  }
  return r;
}

TEST(IdimMechanical, RecoversKnownTruthFromInverseDynamics) {
  const std::vector<double> truth{95.0, 200.0, 20.0, -3.0};
  IdimOptions o;
  o.input_gain = 35.0;
  const auto s = fit_idim(analytic_record(truth, false, o.input_gain), o);
  ASSERT_EQ(s.status, IdimStatus::Solved) << s.message;
  ASSERT_EQ(s.names, (std::vector<std::string>{"J", "B", "Fc", "offset"}));
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(s.theta(i), truth[static_cast<size_t>(i)], 0.01 * std::abs(truth[static_cast<size_t>(i)])) << s.names[static_cast<size_t>(i)];
  EXPECT_LT(s.relative_error_pct, 2.0);
  EXPECT_GT(s.condition_number, 1.0);
  for (int i = 0; i < 4; ++i) EXPECT_GT(s.stddev(i), 0.0);
  // Prediction on the same record equals the fit's own residual figure.
  const auto p = predict_idim(analytic_record(truth, false, o.input_gain), o, s.theta);
  ASSERT_EQ(p.status, IdimStatus::Solved);
  EXPECT_NEAR(p.relative_error_pct, s.relative_error_pct, 1e-9);
}

TEST(IdimMechanical, RecoversAsymmetricFriction) {
  const std::vector<double> truth{95.0, 160.0, 20.0, 240.0, 21.0};
  IdimOptions o;
  o.terms.asymmetric = true;
  o.terms.offset = false;
  const auto s = fit_idim(analytic_record(truth, true, 1.0), o);
  ASSERT_EQ(s.status, IdimStatus::Solved) << s.message;
  ASSERT_EQ(s.names, (std::vector<std::string>{"J", "B_pos", "Fc_pos", "B_neg", "Fc_neg"}));
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(s.theta(i), truth[static_cast<size_t>(i)], 0.02 * truth[static_cast<size_t>(i)]) << s.names[static_cast<size_t>(i)];
}

TEST(IdimMechanical, OneWayMotionCannotSeparateCoulombFromOffset) {
  MechanicalRecord r;
  for (int k = 0; k < 5000; ++k) {  // q' > 0 throughout: sign(q') = 1 = the offset column
    const double t = k / 1000.0;
    r.t_s.push_back(t);
    r.position.push_back(t + 0.01 * std::sin(6 * t));
    r.input.push_back(1.0 + 0.1 * std::cos(6 * t));
  }
  const auto s = fit_idim(r, IdimOptions{});
  EXPECT_EQ(s.status, IdimStatus::RankDeficient) << s.message;
  EXPECT_EQ(s.weak, (std::vector<std::string>{"Fc", "offset"}));
}

TEST(IdimMechanical, RejectsShortAndNonUniformRecordsAndBadOptions) {
  MechanicalRecord r;
  for (int k = 0; k < 100; ++k) {
    r.t_s.push_back(k * 0.001);
    r.position.push_back(0.0);
    r.input.push_back(0.0);
  }
  EXPECT_EQ(fit_idim(r, IdimOptions{}).status, IdimStatus::BadRecord);
  MechanicalRecord u = analytic_record({1, 1, 1, 1}, false, 1.0);
  u.t_s[5000] += 0.0007;
  const auto s = fit_idim(u, IdimOptions{});
  EXPECT_EQ(s.status, IdimStatus::BadRecord);
  EXPECT_NE(s.message.find("uniformly"), std::string::npos) << s.message;
  IdimOptions o;
  o.terms.asymmetric = true;  // with coulomb and offset: collinear
  std::string err;
  EXPECT_FALSE(o.IsValid(&err));
  EXPECT_NE(err.find("collinear"), std::string::npos);
}

}  // namespace
}  // namespace jointdyn::identify

namespace jointdyn::identify {
namespace {
TEST(IdimMechanical, FixedParameterMovesToTheMeasuredSide) {
  const std::vector<double> truth{95.0, 200.0, 20.0, -3.0};
  IdimOptions o;
  o.fixed = {{"J", 95.0}};
  const auto s = fit_idim(analytic_record(truth, false, 1.0), o);
  ASSERT_EQ(s.status, IdimStatus::Solved) << s.message;
  EXPECT_EQ(s.theta(0), 95.0);
  EXPECT_TRUE(s.is_fixed[0]);
  EXPECT_TRUE(std::isnan(s.stddev(0)));
  for (int i = 1; i < 4; ++i) EXPECT_NEAR(s.theta(i), truth[static_cast<size_t>(i)], 0.01 * std::abs(truth[static_cast<size_t>(i)]));
  o.fixed = {{"Kt", 1.0}};
  EXPECT_EQ(fit_idim(analytic_record(truth, false, 1.0), o).status, IdimStatus::BadRecord);
}
}  // namespace
}  // namespace jointdyn::identify
