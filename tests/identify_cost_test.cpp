// tests/identify_cost_test.cpp: the whole-record residual's autodiff Jacobian against central
// differences (Richardson-extrapolated), with and without initial-state columns and robust loss;
// and the compressed form against the per-sample rows.
// (ceres::GradientChecker was tried first: it judges each entry by its own relative error, so
// entries ~1e-8 of their column's largest, or exact zeros next to 4e-12 of rounding, fail it, and
// its Ridders first step of 1 % is too coarse for robustified residuals. The tolerance here is
// relative to the column's largest entry.)
#include <gtest/gtest.h>

#include <cmath>

#include "identify/excitation.hpp"
#include "identify/record_cost.hpp"
#include "model/joint.hpp"

namespace jointdyn::identify {
namespace {

Measurement small_record(bool current, unsigned seed, double duration_s = 0.2) {
  const model::JointParams p = model::paper_joint1();
  ExcitationOptions e;
  e.kind = InputKind::Prbs;
  e.duration_s = duration_s;
  e.dt_s = 1e-3;
  e.amplitude_V = 5;
  e.prbs_bit_s = 0.005;
  const auto t = time_grid(e.duration_s, e.dt_s);
  SensorOptions s;
  s.current = current;
  s.velocity = true;
  s.position_noise_rad = 1e-3;
  s.velocity_noise_rad_s = 0.01;
  s.current_noise_A = 0.01;
  s.seed = seed;
  return synthesize(p, t, excitation(t, e), s);
}

void check(LossKind loss, bool tie, int case_index, bool profile = false, double c = 2.0) {
  const Measurement m = small_record(true, static_cast<unsigned>(case_index + 1));
  std::vector<internal::ChannelData> ch{{0, &m.position_rad, 1e-3}, {1, &m.velocity_rad_s, 0.01},
                                        {2, &m.current_A, 0.01}};
  internal::RecordCost cost(m, ch, tie, 1.0, internal::Robust{loss, c}, profile);
  // Start away from the truth so residuals are not all small.
  double theta[6] = {std::log(0.0013), std::log(0.0008), std::log(2.0), std::log(0.005), std::log(0.09),
                     std::log(0.11)};
  double extra[6] = {0.01, 0.2, 0.05, 0.001, -0.01, 0.002};
  const double* par[2] = {theta, extra};
  const int nr = cost.num_residuals();
  std::vector<double> r(static_cast<size_t>(nr)), j0(static_cast<size_t>(nr) * 6), j1(static_cast<size_t>(nr) * 6);
  double* jac[2] = {j0.data(), j1.data()};
  ASSERT_TRUE(cost.Evaluate(par, r.data(), jac));
  auto eval = [&](std::vector<double>* out) { ASSERT_TRUE(cost.Evaluate(par, out->data(), nullptr)); };
  std::vector<double> rp(r.size()), rm(r.size());
  // Rounding floor of the differences: ~eps |r| / h, i.e. 1e-9 for residuals of 60 sigmas.
  double rmax = 0;
  for (double v : r) rmax = std::max(rmax, std::abs(v));
  const double floor = 1e-8 * (1.0 + rmax);
  int bad = 0;
  for (int b = 0; b < 2; ++b) {
    double* x = b == 0 ? theta : extra;
    const std::vector<double>& J = b == 0 ? j0 : j1;
    for (int c = 0; c < 6; ++c) {
      // Central differences at h and h/2, Richardson-extrapolated (error O(h^4)).
      std::vector<double> d[2];
      for (int level = 0; level < 2; ++level) {
        const double h = (level == 0 ? 1e-5 : 5e-6) * std::max(1.0, std::abs(x[c]));
        const double x0 = x[c];
        x[c] = x0 + h;
        eval(&rp);
        x[c] = x0 - h;
        eval(&rm);
        x[c] = x0;
        d[level].resize(r.size());
        for (size_t k = 0; k < r.size(); ++k) d[level][k] = (rp[k] - rm[k]) / (2 * h);
      }
      double colmax = 0;
      for (int k = 0; k < nr; ++k) colmax = std::max(colmax, std::abs(J[static_cast<size_t>(k * 6 + c)]));
      for (int k = 0; k < nr; ++k) {
        const double u = J[static_cast<size_t>(k * 6 + c)];
        const double n = (4 * d[1][static_cast<size_t>(k)] - d[0][static_cast<size_t>(k)]) / 3;
        if (std::abs(u - n) > 1e-6 * colmax + 1e-6 * std::abs(u) + floor) {
          if (++bad <= 5)
            ADD_FAILURE() << "case " << case_index << " block " << b << " column " << c << " row " << k << ": autodiff "
                          << u << ", numeric " << n << " (column's largest " << colmax << ", residual " << r[static_cast<size_t>(k)]
                          << ")";
        }
      }
    }
  }
  EXPECT_EQ(bad, 0) << "case " << case_index;
}

TEST(IdentifyCost, AutodiffJacobianMatchesNumericSquaredLoss) { check(LossKind::Squared, true, 0); }
TEST(IdentifyCost, AutodiffJacobianMatchesNumericSquaredLoss2) { check(LossKind::Squared, true, 2); }
TEST(IdentifyCost, AutodiffJacobianMatchesNumericUntiedKe) { check(LossKind::Squared, false, 1); }
TEST(IdentifyCost, AutodiffJacobianMatchesNumericProfiledQ0) { check(LossKind::Squared, true, 4, true); }

// Robust loss: residuals here are 0.5 to 100 sigmas, so c = 2 puts most of them beyond Huber's
// kink and c = 20 puts them on both sides of it.
TEST(IdentifyCost, AutodiffJacobianMatchesNumericHuber) { check(LossKind::Huber, true, 0); }
TEST(IdentifyCost, AutodiffJacobianMatchesNumericHuberBothSidesOfKink) { check(LossKind::Huber, true, 5, false, 20.0); }
TEST(IdentifyCost, AutodiffJacobianMatchesNumericHuberProfiledQ0) { check(LossKind::Huber, true, 4, true); }
TEST(IdentifyCost, AutodiffJacobianMatchesNumericCauchy) { check(LossKind::Cauchy, true, 1); }
TEST(IdentifyCost, AutodiffJacobianMatchesNumericCauchyProfiledUntied) { check(LossKind::Cauchy, false, 3, true); }

// The compressed form hands Ceres 13 residuals instead of one per sample; it must carry the same
// cost, normal matrix J^T J and gradient J^T r as the per-sample rows, so every Gauss-Newton and
// Levenberg-Marquardt step is the same.
void check_compressed(bool profile, unsigned seed, double q_offset) {
  // 1001 samples: several of the compressed form's 256-row blocks, merged.
  Measurement m = small_record(true, seed, 1.0);
  for (double& q : m.position_rad) q += q_offset;  // centring a large offset must lose nothing
  std::vector<internal::ChannelData> ch{{0, &m.position_rad, 1e-3}, {1, &m.velocity_rad_s, 0.01},
                                        {2, &m.current_A, 0.01}};
  internal::RecordCost rows(m, ch, true, 1.0, internal::Robust{}, profile);
  internal::RecordCost comp(m, ch, true, 1.0, internal::Robust{}, profile, internal::Residuals::Compressed);
  ASSERT_EQ(comp.num_residuals(), internal::RecordCost::kCompressedRows);
  ASSERT_EQ(comp.rows(), rows.rows());
  double theta[6] = {std::log(0.0013), std::log(0.0008), std::log(2.0), std::log(0.005), std::log(0.09), 0.0};
  double extra[6] = {0.01, 0.2, 0.05, 0.001, -0.01, 0.002};  // the q offset is left in the residual
  const double* par[2] = {theta, extra};
  auto dense = [&](const internal::RecordCost& c, Eigen::MatrixXd* J, Eigen::VectorXd* r) {
    const int nr = c.num_residuals();
    std::vector<double> res(static_cast<size_t>(nr)), j0(static_cast<size_t>(nr) * 6), j1(static_cast<size_t>(nr) * 6);
    double* jac[2] = {j0.data(), j1.data()};
    ASSERT_TRUE(c.Evaluate(par, res.data(), jac));
    J->resize(nr, 12);
    r->resize(nr);
    for (int k = 0; k < nr; ++k) {
      (*r)(k) = res[static_cast<size_t>(k)];
      for (int i = 0; i < 6; ++i) {
        (*J)(k, i) = j0[static_cast<size_t>(k * 6 + i)];
        (*J)(k, 6 + i) = j1[static_cast<size_t>(k * 6 + i)];
      }
    }
  };
  Eigen::MatrixXd J, Jc;
  Eigen::VectorXd r, rc;
  dense(rows, &J, &r);
  dense(comp, &Jc, &rc);
  EXPECT_NEAR(rc.squaredNorm(), r.squaredNorm(), 1e-10 * r.squaredNorm());
  const Eigen::MatrixXd N = J.transpose() * J, Nc = Jc.transpose() * Jc;
  for (int a = 0; a < 12; ++a)
    for (int b = 0; b < 12; ++b)
      EXPECT_NEAR(Nc(a, b), N(a, b), 1e-9 * std::sqrt(N(a, a) * N(b, b)) + 1e-300) << "J^T J (" << a << ", " << b << ")";
  const Eigen::VectorXd g = J.transpose() * r, gc = Jc.transpose() * rc;
  for (int a = 0; a < 12; ++a)
    EXPECT_NEAR(gc(a), g(a), 1e-9 * std::sqrt(N(a, a)) * r.norm() + 1e-300) << "J^T r (" << a << ")";
  // Without Jacobians (Ceres's candidate-point evaluations) only the cost is needed.
  std::vector<double> res(internal::RecordCost::kCompressedRows);
  ASSERT_TRUE(comp.Evaluate(par, res.data(), nullptr));
  double cost = 0;
  for (double v : res) cost += v * v;
  EXPECT_NEAR(cost, r.squaredNorm(), 1e-10 * r.squaredNorm());
}

// set_sigma after an evaluation: asked again at the same parameters, the compressed form
// reweights its kept per-channel matrices instead of simulating; the result must be what a cost
// built with the new levels gives (and the cost-only pass must see the new levels too).
TEST(IdentifyCost, CompressedFormReweightedBySetSigmaEqualsAFreshCost) {
  const Measurement m = small_record(true, 11, 1.0);
  std::vector<internal::ChannelData> ch{{0, &m.position_rad, 1e-3}, {1, &m.velocity_rad_s, 0.01},
                                        {2, &m.current_A, 0.01}};
  internal::RecordCost kept(m, ch, true, 1.0, internal::Robust{}, true, internal::Residuals::Compressed);
  ch[0].sigma = 3e-3;  // position and current levels change, velocity keeps its own
  ch[2].sigma = 0.004;
  internal::RecordCost fresh(m, ch, true, 1.0, internal::Robust{}, true, internal::Residuals::Compressed);
  double theta[6] = {std::log(0.0013), std::log(0.0008), std::log(2.0), std::log(0.005), std::log(0.09), 0.0};
  double extra[6] = {0.01, 0.2, 0.05, 0.0, -0.01, 0.002};
  const double* par[2] = {theta, extra};
  constexpr int nr = internal::RecordCost::kCompressedRows;
  auto normal = [&](const internal::RecordCost& c, Eigen::MatrixXd* N, Eigen::VectorXd* g, double* cost) {
    std::vector<double> res(nr), j0(nr * 6), j1(nr * 6);
    double* jac[2] = {j0.data(), j1.data()};
    ASSERT_TRUE(c.Evaluate(par, res.data(), jac));
    Eigen::MatrixXd J(nr, 12);
    Eigen::VectorXd r(nr);
    for (int k = 0; k < nr; ++k) {
      r(k) = res[static_cast<size_t>(k)];
      for (int i = 0; i < 6; ++i) {
        J(k, i) = j0[static_cast<size_t>(k * 6 + i)];
        J(k, 6 + i) = j1[static_cast<size_t>(k * 6 + i)];
      }
    }
    *N = J.transpose() * J;
    *g = J.transpose() * r;
    *cost = r.squaredNorm();
  };
  Eigen::MatrixXd N0, N1, Nf;
  Eigen::VectorXd g0, g1, gf;
  double c0 = 0, c1 = 0, cf = 0;
  normal(kept, &N0, &g0, &c0);
  kept.set_sigma(0, 3e-3);
  kept.set_sigma(2, 0.004);
  normal(kept, &N1, &g1, &c1);
  normal(fresh, &Nf, &gf, &cf);
  EXPECT_GT(std::abs(c1 - c0), 0.1 * c0);  // the levels did change the cost
  EXPECT_NEAR(c1, cf, 1e-12 * cf);
  for (int a = 0; a < 12; ++a) {
    for (int b = 0; b < 12; ++b)
      EXPECT_NEAR(N1(a, b), Nf(a, b), 1e-12 * std::sqrt(Nf(a, a) * Nf(b, b)) + 1e-300) << "J^T J (" << a << ", " << b << ")";
    EXPECT_NEAR(g1(a), gf(a), 1e-12 * std::sqrt(Nf(a, a) * cf) + 1e-300) << "J^T r (" << a << ")";
  }
  std::vector<double> res(nr);
  ASSERT_TRUE(kept.Evaluate(par, res.data(), nullptr));
  double cost = 0;
  for (double v : res) cost += v * v;
  EXPECT_NEAR(cost, cf, 1e-12 * cf);
}

TEST(IdentifyCost, CompressedFormCarriesTheSameCostNormalMatrixAndGradient) { check_compressed(false, 7, 0.0); }
TEST(IdentifyCost, CompressedFormProfiledQ0) { check_compressed(true, 8, 0.0); }
TEST(IdentifyCost, CompressedFormProfiledQ0LargeOffset) { check_compressed(true, 9, 1000.0); }

// for_each_weighted_row hands over, one at a time and in row order, exactly the rows Evaluate
// writes (EXPECT_EQ: the same operations, so the same bits), for the blocks asked for only;
// with the position profiled (two simulations), a robust loss and the motor terms.
void check_streamed_rows(LossKind loss, bool profile, bool motor, internal::RowWants want) {
  const Measurement m = small_record(true, 12, 0.3);
  std::vector<internal::ChannelData> ch{{0, &m.position_rad, 1e-3}, {2, &m.current_A, 0.01}};
  internal::MotorModel mm;
  mm.on = motor;
  mm.coulomb = motor;
  mm.deadzone = motor;
  mm.delay_samples = motor ? 2 : 0;
  const internal::RecordCost cost(m, ch, true, 1.0, internal::Robust{loss, 2.0}, profile,
                                  internal::Residuals::PerSample, mm);
  double theta[6] = {std::log(0.0013), std::log(0.0008), std::log(2.0), std::log(0.005), std::log(0.09), 0.0};
  double extra[6] = {0.01, 0.2, 0.05, 0.001, -0.01, 0.002};
  double terms[3] = {0.004, 0.1, 0.2};
  const double* par[3] = {theta, extra, terms};
  const size_t nr = static_cast<size_t>(cost.num_residuals());
  std::vector<double> r(nr), j0(nr * 6), j1(nr * 6), j2(nr * 3);
  double* jac[3] = {j0.data(), j1.data(), j2.data()};
  ASSERT_TRUE(cost.Evaluate(par, r.data(), jac));
  size_t row = 0;
  int bad = 0;
  auto same = [&](const double* got, const std::vector<double>& J, size_t w, const char* what) {
    for (size_t i = 0; i < w; ++i)
      if (got[i] != J[row * w + i] && ++bad <= 5) ADD_FAILURE() << what << " row " << row << " entry " << i;
  };
  ASSERT_TRUE(cost.for_each_weighted_row(par, want, [&](const internal::WeightedRow& w) {
    ASSERT_EQ(w.k * ch.size() + w.channel, row);
    EXPECT_EQ(w.r, r[row]) << "row " << row;
    ASSERT_EQ(w.d_theta != nullptr, want.theta);
    ASSERT_EQ(w.d_extra != nullptr, want.extra);
    ASSERT_EQ(w.d_terms != nullptr, want.terms && motor);
    if (w.d_theta) same(w.d_theta, j0, 6, "d theta");
    if (w.d_extra) same(w.d_extra, j1, 6, "d extra");
    if (w.d_terms) same(w.d_terms, j2, 3, "d terms");
    ++row;
  }));
  EXPECT_EQ(row, nr);
  EXPECT_EQ(bad, 0);
}

TEST(IdentifyCost, StreamedRowsAreTheEvaluatedRows) { check_streamed_rows(LossKind::Squared, false, false, {}); }
TEST(IdentifyCost, StreamedRowsProfiledQ0) { check_streamed_rows(LossKind::Squared, true, false, {}); }
TEST(IdentifyCost, StreamedRowsProfiledCauchyMotorTerms) { check_streamed_rows(LossKind::Cauchy, true, true, {}); }
TEST(IdentifyCost, StreamedRowsOnlyTheBlocksAskedFor) {
  check_streamed_rows(LossKind::Huber, true, false, {true, false, false});
  check_streamed_rows(LossKind::Squared, true, true, {false, true, true});
  check_streamed_rows(LossKind::Squared, true, true, {false, true, false});
}

TEST(IdentifyCost, ResidualIsZeroAtTheTruthForNoiselessData) {
  const model::JointParams p = model::paper_joint1();
  const auto t = time_grid(0.1, 1e-3);
  ExcitationOptions e;
  const Measurement m = synthesize(p, t, excitation(t, e), SensorOptions{});
  std::vector<internal::ChannelData> ch{{0, &m.position_rad, 1e-3}, {2, &m.current_A, 1e-2}};
  internal::RecordCost cost(m, ch, true, 1.0, internal::Robust{});
  double theta[6] = {std::log(0.001), std::log(0.001), std::log(2.5), std::log(0.004), std::log(0.1), 0.0};
  double extra[6] = {0, 0, 0, 0, 0, 0};
  const double* params[2] = {theta, extra};
  std::vector<double> r(static_cast<size_t>(cost.num_residuals()));
  ASSERT_TRUE(cost.Evaluate(params, r.data(), nullptr));
  double worst = 0;
  for (double v : r) worst = std::max(worst, std::abs(v));
  EXPECT_LT(worst, 1e-9);
  // Step response current at t = 0.1 s: i -> V / R as the motor speeds up only for large B;
  // here check the first sample after the step exactly: i(dt) from the ZOH model is > 0.
  EXPECT_GT(m.current_A[1], 0.0);
}

}  // namespace
}  // namespace jointdyn::identify
