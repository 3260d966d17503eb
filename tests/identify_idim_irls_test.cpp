// tests/identify_idim_irls_test.cpp: the robust losses of IDIM (Huber, Cauchy by iteratively
// reweighted least squares) against known truth with outliers, and identify::run_fit's dispatch
// of a FitRequest to the IDIM-LS path with the common part of the result filled.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "identify/fit_request.hpp"
#include "identify/mechanical.hpp"

namespace jointdyn::identify {
namespace {

constexpr double kPi = 3.14159265358979323846;
const std::vector<double> kTruth{95.0, 200.0, 20.0, -3.0};  // J, B, Fc, offset (EMPS-like)

// Inverse dynamics of an analytic motion, white noise of 1 N on the force and, every
// `spike_every` samples, a one-sided +spike_N outlier (a glitching amplifier), so that the
// squared loss is pulled towards a positive offset.
MechanicalRecord record_with_outliers(int spike_every, double spike_N, unsigned seed = 7) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  MechanicalRecord r;
  for (int k = 0; k < 20000; ++k) {
    const double t = k / 1000.0, w1 = 2 * kPi * 0.5, w2 = 2 * kPi * 1.7;
    const double q = 0.1 * std::sin(w1 * t) + 0.02 * std::sin(w2 * t + 0.3);
    const double qd = 0.1 * w1 * std::cos(w1 * t) + 0.02 * w2 * std::cos(w2 * t + 0.3);
    const double qdd = -0.1 * w1 * w1 * std::sin(w1 * t) - 0.02 * w2 * w2 * std::sin(w2 * t + 0.3);
    double F = kTruth[0] * qdd + kTruth[1] * qd + kTruth[2] * (qd > 0 ? 1 : qd < 0 ? -1 : 0) + kTruth[3];
    F += noise(rng);
    if (spike_every > 0 && k % spike_every == 0) F += spike_N;
    r.t_s.push_back(t);
    r.position.push_back(q);
    r.input.push_back(F);
  }
  return r;
}

IdimOptions options(LossKind loss) {
  IdimOptions o;
  o.decimation = 1;  // keep each outlier in its own row (decimation would spread it)
  o.loss = loss;
  return o;
}

TEST(IdimRobust, HuberAndCauchyResistOneSidedOutliersThatBiasLeastSquares) {
  const MechanicalRecord rec = record_with_outliers(50, 60.0);  // 2 % of the rows, +60 N
  const IdimSummary ls = fit_idim(rec, options(LossKind::Squared));
  ASSERT_EQ(ls.status, IdimStatus::Solved) << ls.message;
  const double ls_bias = std::abs(ls.theta(3) - kTruth[3]);
  EXPECT_GT(ls_bias, 0.8) << "the squared loss should be pulled by the outliers (mean shift 1.2 N)";
  for (LossKind k : {LossKind::Huber, LossKind::Cauchy}) {
    const IdimSummary s = fit_idim(rec, options(k));
    ASSERT_EQ(s.status, IdimStatus::Solved) << to_string(k) << ": " << s.message;
    EXPECT_EQ(s.loss, k);
    EXPECT_GE(s.irls_iterations, 1) << to_string(k);
    EXPECT_TRUE(s.irls_converged) << to_string(k);
    EXPECT_GT(s.downweighted_rows, 0u) << to_string(k);
    EXPECT_LT(std::abs(s.theta(3) - kTruth[3]), 0.3 * ls_bias) << to_string(k) << " offset " << s.theta(3);
    for (int i = 0; i < 3; ++i)
      EXPECT_NEAR(s.theta(i), kTruth[static_cast<size_t>(i)], 0.02 * kTruth[static_cast<size_t>(i)])
          << to_string(k) << " " << s.names[static_cast<size_t>(i)];
    for (int i = 0; i < 4; ++i) EXPECT_GT(s.stddev(i), 0.0) << to_string(k);
    EXPECT_NE(s.message.find("IRLS"), std::string::npos) << s.message;
  }
}

TEST(IdimRobust, WithoutOutliersTheRobustFitAgreesWithLeastSquares) {
  const MechanicalRecord rec = record_with_outliers(0, 0.0);
  const IdimSummary ls = fit_idim(rec, options(LossKind::Squared));
  const IdimSummary hu = fit_idim(rec, options(LossKind::Huber));
  ASSERT_EQ(ls.status, IdimStatus::Solved);
  ASSERT_EQ(hu.status, IdimStatus::Solved);
  EXPECT_EQ(ls.irls_iterations, 0);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(hu.theta(i), ls.theta(i), 2.0 * ls.stddev(i)) << ls.names[static_cast<size_t>(i)];
}

TEST(IdimRobust, OptionsRejectANonPositiveScale) {
  IdimOptions o;
  o.loss = LossKind::Huber;
  o.loss_scale = 0.0;
  std::string err;
  EXPECT_FALSE(o.IsValid(&err));
  EXPECT_NE(err.find("loss_scale"), std::string::npos) << err;
}

TEST(FitRequest, MechanicalRequestRunsIdimAndFillsTheCommonPart) {
  FitRequest req;
  req.family = ModelFamily::Mechanical;
  req.prismatic = true;
  req.idim.fixed = {{"J", 95.0}};
  std::string err;
  EXPECT_FALSE(req.IsValid(&err));  // no record yet
  EXPECT_NE(err.find("exactly one record"), std::string::npos) << err;
  req.mechanical_records.push_back(record_with_outliers(0, 0.0));
  ASSERT_TRUE(req.IsValid(&err)) << err;
  const FitResult r = run_fit(req);
  EXPECT_EQ(r.family, ModelFamily::Mechanical);
  ASSERT_EQ(r.outcome, FitOutcome::Solved) << r.message;
  ASSERT_EQ(r.parameters.size(), 4u);
  EXPECT_EQ(r.parameters[0].name, "J");
  EXPECT_EQ(r.parameters[0].unit, "kg");
  EXPECT_TRUE(r.parameters[0].fixed);
  EXPECT_FALSE(r.parameters[0].identifiable);
  EXPECT_EQ(r.parameters[0].value, 95.0);
  EXPECT_EQ(r.parameters[1].unit, "N s/m");
  EXPECT_TRUE(r.parameters[1].identifiable);
  EXPECT_NEAR(r.parameters[1].value, kTruth[1], 0.02 * kTruth[1]);
  EXPECT_EQ(r.mechanical.status, IdimStatus::Solved);
  EXPECT_TRUE(r.undetermined.empty());
}

TEST(FitRequest, RecordsOfTheOtherFamilyAreInvalid) {
  FitRequest req;  // voltage-driven by default
  std::string err;
  EXPECT_FALSE(req.IsValid(&err));
  EXPECT_NE(err.find("no record"), std::string::npos) << err;
  req.mechanical_records.push_back(record_with_outliers(0, 0.0));
  EXPECT_FALSE(req.IsValid(&err));
  EXPECT_NE(err.find("not mechanical"), std::string::npos) << err;
  req.family = ModelFamily::Mechanical;
  req.records.emplace_back();
  EXPECT_FALSE(req.IsValid(&err));
  EXPECT_NE(err.find("not voltage-driven"), std::string::npos) << err;
}

}  // namespace
}  // namespace jointdyn::identify
