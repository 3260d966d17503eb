// Arm identification (issue 25): the Newton-Euler regressor against KDL's inverse dynamics, the
// base parameters of the Panda (64, Gaz et al. 2019) and the PUMA 560, and IDIM-WLS on synthetic
// logs with a real logger's faults (tests/arm_log_util.hpp): the truth's base combinations within
// 2 sigma, and a log that excites too little reported as such.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "arm_log_util.hpp"
#include "design/arm_excitation.hpp"
#include "identify/arm_consistent.hpp"
#include "identify/arm_fit.hpp"
#include "io/config/arm_config.hpp"
#include "io/config/urdf_reader.hpp"
#include "model/arm_base_parameters.hpp"
#include "model/arm_dynamics.hpp"
#include "model/arm_regressor.hpp"

using namespace jointdyn;

namespace {

model::ArmModel puma() { return io::load_arm_config("configs/puma560.yaml").arm; }

model::ArmModel panda() {
  model::ArmModel arm;
  arm.segments = io::read_urdf_chain("../shared/data/arms/panda.urdf", "panda_link0", "panda_link7");
  for (const auto* s : arm.moving()) {
    model::JointParams m;
    m.name = s->joint_name;
    m.gear_ratio = 100.0, m.motor_inertia_kg_m2 = 5e-5, m.motor_damping_Nms_per_rad = 1e-4;
    arm.motors.push_back(m);
    arm.coulomb_friction_Nm.push_back(0.5);
  }
  return arm;
}

// Y pi against KDL's RNE (rotors included) plus the friction terms, at random states.
void expect_regressor_matches_kdl(const model::ArmModel& arm, const char* name) {
  const model::ArmRegressor reg(arm);
  const model::ArmDynamics dyn(arm);
  Eigen::VectorXd pi = reg.parameters(arm);
  const int n = reg.dof(), nt = reg.terms().count();
  for (int k = 0; k < n; ++k) pi[reg.joint_terms_begin() + nt * k + 3] = 0.1 * (k + 1);  // offsets
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int s = 0; s < 20; ++s) {
    Eigen::VectorXd q(n), qd(n), qdd(n), tau;
    for (int k = 0; k < n; ++k) q[k] = u(rng), qd[k] = u(rng), qdd[k] = 3.0 * u(rng);
    dyn.inverse_dynamics(q, qd, qdd, tau, true);
    for (int k = 0; k < n; ++k) {
      const double Fv = pi[reg.joint_terms_begin() + nt * k + 1], Fc = pi[reg.joint_terms_begin() + nt * k + 2];
      tau[k] += Fv * qd[k] + Fc * (qd[k] > 0 ? 1.0 : -1.0) + 0.1 * (k + 1);
    }
    const Eigen::VectorXd Ypi = reg.compute(q, qd, qdd) * pi;
    for (int k = 0; k < n; ++k) EXPECT_NEAR(Ypi[k], tau[k], 1e-10 * std::max(1.0, std::abs(tau[k]))) << name << " state " << s << " joint " << k;
  }
}

}  // namespace

TEST(ArmRegressor, MatchesKdlInverseDynamicsPuma) { expect_regressor_matches_kdl(puma(), "puma560"); }
TEST(ArmRegressor, MatchesKdlInverseDynamicsPanda) { expect_regressor_matches_kdl(panda(), "panda"); }

TEST(ArmRegressor, LinkParametersRoundTrip) {
  Eigen::Matrix3d Ic;
  Ic << 0.3, 0.01, -0.02, 0.01, 0.2, 0.03, -0.02, 0.03, 0.25;
  const Eigen::Vector3d c(0.1, -0.2, 0.05);
  const auto p = model::link_parameters(2.5, c, Ic);
  EXPECT_DOUBLE_EQ(p[0], 2.5);
  EXPECT_NEAR(p[9], 0.25 + 2.5 * (0.01 + 0.04), 1e-15);  // Izz about the origin: parallel axis
  double m;
  Eigen::Vector3d c2;
  Eigen::Matrix3d I2;
  model::link_inertials(p, &m, &c2, &I2);
  EXPECT_NEAR((c2 - c).norm(), 0.0, 1e-15);
  EXPECT_NEAR((I2 - Ic).norm(), 0.0, 1e-14);
}

// Gaz, Cognetti, Oliva, Robuffo Giordano, De Luca (2019), RA-L 4(4): 43 inertial + 21 friction.
TEST(ArmBaseParameters, PandaHas64WithViscousCoulombOffset) {
  const model::ArmModel arm = panda();
  model::ArmJointTerms terms;
  terms.armature = false;
  const model::ArmRegressor reg(arm, terms);
  const model::BaseParameters b = model::base_parameters(reg, arm);
  EXPECT_EQ(b.status, model::BaseParameterStatus::Ok) << b.message;
  EXPECT_EQ(reg.num_parameters(), 7 * 13);
  EXPECT_EQ(b.count(), 64);
  EXPECT_EQ(b.inertial_count, 43);
  EXPECT_EQ(b.joint_term_count, 21);
}

TEST(ArmBaseParameters, PandaWithArmature) {
  const model::ArmModel arm = panda();
  const model::ArmRegressor reg(arm);
  const model::BaseParameters b = model::base_parameters(reg, arm);
  EXPECT_EQ(b.status, model::BaseParameterStatus::Ok) << b.message;
  // Armature adds 5: joint 1's rotor regroups into link 1's Izz (same fixed axis), joint 2's into
  // link 2's Izz (axis 2 perpendicular to a vertical axis 1: Khalil & Dombre's ZZ2R = ZZ2 + Ia2 + ...).
  EXPECT_EQ(b.count(), 69);
  EXPECT_EQ(b.inertial_count, 43);
}

TEST(ArmBaseParameters, PumaCountAndRegrouping) {
  const model::ArmModel arm = puma();
  const model::ArmRegressor reg(arm);
  const model::BaseParameters b = model::base_parameters(reg, arm);
  EXPECT_EQ(b.status, model::BaseParameterStatus::Ok) << b.message;
  // 15 inertial (1 of link 1, 7 of link 2, 7 of link 3, as Khalil & Dombre's PUMA table for the
  // first three links) with Ia1 and Ia2 regrouped into them, then Ia3 and Fv, Fc, offset of each joint.
  EXPECT_EQ(b.count(), 25);
  EXPECT_EQ(b.inertial_count, 15);
  EXPECT_EQ(b.joint_term_count, 10);
  // Y pi = Y_b (K pi) at states the basis was not built from.
  const Eigen::VectorXd pi = reg.parameters(arm);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int s = 0; s < 10; ++s) {
    Eigen::VectorXd q(3), qd(3), qdd(3);
    for (int k = 0; k < 3; ++k) q[k] = u(rng), qd[k] = u(rng), qdd[k] = u(rng);
    const Eigen::MatrixXd Y = reg.compute(q, qd, qdd);
    EXPECT_LT((Y * pi - b.base_columns(Y) * b.base_of(pi)).norm(), 1e-10);
  }
  // ZZ2R = ZZ2 + a2^2 M3 + Ia2 (a2 = 0.4318 m), ZZ1R gathers Ia1.
  EXPECT_EQ(b.combinations[7], "link2.Izz + 0.186451 link3.m + joint2.Ia");
  EXPECT_EQ(b.combinations[0], "link1.Izz + link2.Iyy + 0.186451 link3.m + link3.Iyy + joint1.Ia");
}

namespace {

struct PumaCase {
  model::ArmModel arm = puma();
  model::ArmRegressor reg{arm};
  model::BaseParameters base = model::base_parameters(reg, arm);
  model::ArmDynamics dyn{arm};
  test::ArmFriction fr;
  Eigen::VectorXd truth;  // base parameters of the simulated arm
  PumaCase() {
    const int n = reg.dof(), nt = reg.terms().count();
    Eigen::VectorXd pi = reg.parameters(arm);
    fr.fv.resize(n), fr.fc = Eigen::Vector3d(2.0, 3.0, 1.5), fr.offset = Eigen::Vector3d(0.5, -1.0, 0.3);
    for (int k = 0; k < n; ++k) {
      const int c = reg.joint_terms_begin() + nt * k;
      fr.fv[k] = pi[c + 1];
      pi[c + 2] = fr.fc[k];
      pi[c + 3] = fr.offset[k];
    }
    truth = base.base_of(pi);
  }
};

}  // namespace

// The share of base parameters within 2 sigma of the truth's combinations over the seeds: about
// 95 % for Gaussian estimates, inside the 90-97 %; printed and kept as a test property.
void expect_nominal_share(int inside, int total, const char* arm) {
  const double share = static_cast<double>(inside) / total;
  EXPECT_GE(share, 0.90) << arm << ": " << inside << " of " << total;
  EXPECT_LE(share, 0.97) << arm << ": " << inside << " of " << total;
  ::testing::Test::RecordProperty("share_within_2_sigma", std::to_string(share));
  std::printf("%s: %d of %d base parameters within 2 sigma (%.1f %%)\n", arm, inside, total, 100.0 * share);
}

// 50 logs of 10 s with a logger's faults (jitter 0.7-2.1 ms, 5 % repeated rows, 8.5 ms skipped
// every 5 s), 2e-5 rad encoder steps and 1 N m torque noise: the share of base parameters within
// 2 sigma of the truth's combinations should be about 95 % (Gaussian), inside 90-97 %. The
// decimated noise fills 85 % of the new band (decimate()'s edge at 80 %, and its transition),
// which the covariance allows for (ArmFitSummary::band_fill; without it: 90.2 %). Measured: 93.4 %.
TEST(ArmFit, PumaBaseParametersWithinTwoSigma) {
  const PumaCase c;
  int inside = 0, total = 0;
  for (unsigned seed = 1; seed <= 50; ++seed) {
    test::ArmLogOptions lo;
    lo.seed = seed;
    lo.duration_s = 10.0;
    lo.noise_Nm = 1.0;
    const identify::ArmRecord rec = test::synthetic_arm_log(c.dyn, c.fr, lo);
    const identify::ArmFitSummary f = identify::fit_arm(c.reg, c.base, rec, {});
    ASSERT_EQ(f.status, identify::ArmFitStatus::Solved) << "seed " << seed << ": " << f.message;
    for (int i = 0; i < c.base.count(); ++i, ++total) inside += std::abs(f.theta[i] - c.truth[i]) <= 2.0 * f.stddev[i];
    if (seed == 1) {
      EXPECT_GT(f.signals.repeated_rows, 100u);
      EXPECT_GE(f.signals.max_gap_s, 8.5e-3);
      EXPECT_TRUE(f.signals.cutoff_from_data);
      EXPECT_NEAR(f.signals.cutoff_Hz, 5.0 * f.signals.motion_bandwidth_Hz, 1e-9);
      // White noise through decimate(): variance times 0.8 / r.
      const double expected = 1.0 * std::sqrt(0.8 / f.signals.decimation);
      // (above it by the model's own error: the filters' lag on q'', the sign at reversals)
      for (const auto& j : f.joints) {
        EXPECT_GT(j.sigma_Nm, 0.8 * expected);
        EXPECT_LT(j.sigma_Nm, 2.0 * expected) << "expected " << expected;
      }
    }
  }
  expect_nominal_share(inside, total, "PUMA");
}

// Only the base joint moves: gravity and the outer links' inertia are seen at one pose, so most
// base parameters are not identifiable; those that are and the combinations reported match the truth.
TEST(ArmFit, LogThatExcitesTooLittleIsReported) {
  const PumaCase c;
  test::ArmLogOptions lo;
  lo.duration_s = 10.0;
  lo.moving = {true, false, false};
  const identify::ArmRecord rec = test::synthetic_arm_log(c.dyn, c.fr, lo);
  const identify::ArmFitSummary f = identify::fit_arm(c.reg, c.base, rec, {});
  ASSERT_EQ(f.status, identify::ArmFitStatus::NotIdentifiable) << f.message;
  EXPECT_FALSE(f.combinations.empty());
  int alone = 0;
  for (int i = 0; i < c.base.count(); ++i) {
    if (!f.identifiable[static_cast<size_t>(i)]) continue;
    ++alone;
    EXPECT_LE(std::abs(f.theta[i] - c.truth[i]), 4.0 * f.stddev[i]) << c.base.combinations[static_cast<size_t>(i)];
  }
  EXPECT_GT(alone, 0);
  EXPECT_LT(alone, c.base.count());
  for (const auto& comb : f.combinations)
    EXPECT_LE(std::abs(comb.value - comb.base_coefficients.dot(c.truth)), 4.0 * comb.stddev + 1e-9) << comb.base_text;
}

// Every joint moves, but by 0.05 rad: the collinearity test passes most base parameters (21 of 25),
// while many of them have a relative std far above 10 % (link2.Ixx - link2.Iyy: -139 +- 235 against
// -1.37): those are "poorly determined" (13), and the ones left "identifiable" are the ones the log
// pins (within 4 sigma of the truth, so within 40 % of their value). The log moving 0.8 rad has 10
// (the parameters whose truth is 0 among them).
TEST(ArmFit, PoorlyExcitingLogMarksPoorlyDeterminedParameters) {
  const PumaCase c;
  test::ArmLogOptions lo;
  lo.duration_s = 10.0;
  lo.noise_Nm = 1.0;
  lo.amplitude_rad = 0.05;
  const identify::ArmFitSummary f = identify::fit_arm(c.reg, c.base, test::synthetic_arm_log(c.dyn, c.fr, lo), {});
  ASSERT_NE(f.status, identify::ArmFitStatus::BadRecord) << f.message;
  int poor = 0, well = 0;
  for (int i = 0; i < c.base.count(); ++i) {
    const std::string v = f.verdict(i), name = c.base.combinations[static_cast<size_t>(i)];
    if (v == "poorly determined") {
      ++poor;
      EXPECT_GT(f.relative_std_pct[i], 10.0) << name;
    } else if (v == "identifiable") {
      ++well;
      EXPECT_LE(f.relative_std_pct[i], 10.0) << name;
      EXPECT_LE(std::abs(f.theta[i] - c.truth[i]), 4.0 * f.stddev[i]) << name;
    }
  }
  EXPECT_GT(poor, 5);
  EXPECT_GT(well, 0);
  EXPECT_NE(f.message.find("poorly determined (relative std above 10 %)"), std::string::npos) << f.message;
  lo.amplitude_rad = 0.8;
  const identify::ArmFitSummary g = identify::fit_arm(c.reg, c.base, test::synthetic_arm_log(c.dyn, c.fr, lo), {});
  ASSERT_EQ(g.status, identify::ArmFitStatus::Solved) << g.message;
  const auto poor_g = std::count(g.poorly_determined.begin(), g.poorly_determined.end(), true);
  EXPECT_LT(poor_g, poor) << "0.8 rad: " << poor_g << ", 0.05 rad: " << poor;
  std::printf("poorly determined: %d of %d at 0.05 rad, %d at 0.8 rad\n", poor, c.base.count(), static_cast<int>(poor_g));
}

namespace {
identify::ArmRecord slice(const identify::ArmRecord& r, double from, double to) {
  const size_t n = r.t_s.size(), a = static_cast<size_t>(from * n), b = static_cast<size_t>(to * n);
  identify::ArmRecord s;
  s.t_s.assign(r.t_s.begin() + static_cast<std::ptrdiff_t>(a), r.t_s.begin() + static_cast<std::ptrdiff_t>(b));
  s.q_rad = r.q_rad.middleRows(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b - a));
  s.tau_Nm = r.tau_Nm.middleRows(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b - a));
  return s;
}

// The Panda as the two Panda fits simulate it: viscous 0.5 and Coulomb 0.8 on every joint (the
// wrists' torque mostly friction), offsets 0.1-0.4 N m, and the truth's base parameters.
struct PandaCase {
  model::ArmModel arm = panda();
  model::ArmRegressor reg{arm};
  model::BaseParameters base = model::base_parameters(reg, arm);
  model::ArmDynamics dyn{arm};
  test::ArmFriction fr;
  Eigen::VectorXd truth;
  PandaCase() {
    fr.fv = Eigen::VectorXd::Constant(7, 0.5), fr.fc = Eigen::VectorXd::Constant(7, 0.8);
    fr.offset = Eigen::VectorXd::LinSpaced(7, 0.1, 0.4);
    Eigen::VectorXd pi = reg.parameters(arm);
    for (int k = 0; k < 7; ++k) {
      const int t = reg.joint_terms_begin() + 4 * k;
      pi[t + 1] = fr.fv[k], pi[t + 2] = fr.fc[k], pi[t + 3] = fr.offset[k];
    }
    truth = base.base_of(pi);
  }
};
}  // namespace

// The Panda from a 20 s log with a logger's faults, wrist joints whose torque is mostly friction
// and an offset on every joint: identified on the first 70 %, validated on the last 30 %.
TEST(ArmFit, PandaIdentifiedOnSeventyValidatedOnThirtyPercent) {
  const PandaCase c;
  const model::ArmModel& arm = c.arm;
  const model::ArmRegressor& reg = c.reg;
  const model::BaseParameters& base = c.base;
  const model::ArmDynamics& dyn = c.dyn;
  const test::ArmFriction& fr = c.fr;
  test::ArmLogOptions lo;
  lo.noise_Nm = 0.1;
  lo.amplitude_rad = 0.6;
  const identify::ArmRecord rec = test::synthetic_arm_log(dyn, fr, lo);
  const identify::ArmFitSummary f = identify::fit_arm(reg, base, slice(rec, 0.0, 0.7), {});
  ASSERT_EQ(f.status, identify::ArmFitStatus::Solved) << f.message;
  identify::ArmSignalOptions so;
  so.cutoff_Hz = f.signals.cutoff_Hz, so.decimation = f.signals.decimation, so.edge_samples = f.signals.edge_samples;
  const identify::ArmPrediction p = identify::predict_arm(reg, base, f.theta, slice(rec, 0.7, 1.0), so);
  ASSERT_TRUE(p.ok) << p.message;
  // Measured on this seed: 98.1-99.1 % per joint on the last 30 % (rms 0.01-0.07 N m against 0.1 N m
  // of noise before decimation); what is left is the noise in the decimated band and the error of
  // the 69 estimates from 87 rows per joint.
  for (int j = 0; j < 7; ++j) EXPECT_GT(p.joints[static_cast<size_t>(j)].fit_pct, 97.0) << "joint " << j + 1;
  // The truth's combinations within 2 sigma: about 95 % of them (one seed: at least 85 %).
  const Eigen::VectorXd& truth = c.truth;
  int inside = 0;
  for (int i = 0; i < base.count(); ++i) inside += std::abs(f.theta[i] - truth[i]) <= 2.0 * f.stddev[i];
  EXPECT_GE(inside, static_cast<int>(0.85 * base.count())) << inside << " of " << base.count();
  // The nearest physical full set predicts as the base solution does (measured: 0.016 %).
  const identify::ArmConsistentResult pc = identify::consistent_parameters(reg, base, f, reg.parameters(arm));
  ASSERT_TRUE(pc.ok) << pc.message;
  EXPECT_LT(pc.torque_difference_pct, 1.0);
}

// The Panda (69 base parameters) over 50 seeds, as the PUMA above: logs of 10 s with the logger's
// faults, encoder steps, 0.5 N m noise, friction and offsets on every joint; the share of base
// parameters within 2 sigma of the truth's combinations inside 90-97 %. 10 s logs (the README's
// one-off run used 20 s: 93 %) keep 50 fits near 4 s in Release.
TEST(ArmFit, PandaBaseParametersWithinTwoSigma) {
  const PandaCase c;
  const model::ArmModel& arm = c.arm;
  const model::ArmRegressor& reg = c.reg;
  const model::BaseParameters& base = c.base;
  const model::ArmDynamics& dyn = c.dyn;
  const test::ArmFriction& fr = c.fr;
  const Eigen::VectorXd& truth = c.truth;
  int inside = 0, total = 0;
  for (unsigned seed = 1; seed <= 50; ++seed) {
    test::ArmLogOptions lo;
    lo.seed = seed;
    lo.duration_s = 10.0;
    lo.noise_Nm = 0.5;
    lo.amplitude_rad = 0.6;
    const identify::ArmFitSummary f = identify::fit_arm(reg, base, test::synthetic_arm_log(dyn, fr, lo), {});
    ASSERT_EQ(f.status, identify::ArmFitStatus::Solved) << "seed " << seed << ": " << f.message;
    for (int i = 0; i < base.count(); ++i, ++total) inside += std::abs(f.theta[i] - truth[i]) <= 2.0 * f.stddev[i];
  }
  expect_nominal_share(inside, total, "Panda");
}

// The PUMA's published set is not physical (link 1 semi-definite, link 3 breaking the triangle
// inequality); the consistent set nearest to an identified base solution is, and predicts the
// torques within 1 % of the base solution's.
TEST(ArmConsistent, PumaPhysicalAndPredictsLikeTheBaseSolution) {
  const PumaCase c;
  test::ArmLogOptions lo;
  lo.duration_s = 10.0;
  lo.noise_Nm = 1.0;
  const identify::ArmFitSummary f = identify::fit_arm(c.reg, c.base, test::synthetic_arm_log(c.dyn, c.fr, lo), {});
  ASSERT_EQ(f.status, identify::ArmFitStatus::Solved) << f.message;
  const identify::ArmConsistentResult r = identify::consistent_parameters(c.reg, c.base, f, c.reg.parameters(c.arm));
  ASSERT_TRUE(r.ok) << r.message;
  for (int l = 0; l < 3; ++l) {
    double m;
    Eigen::Vector3d com;
    Eigen::Matrix3d Ic;
    model::link_inertials(r.pi.segment<10>(10 * l), &m, &com, &Ic);
    EXPECT_GT(m, 0.0) << "link " << l + 1;
    const model::InertiaCheck chk = model::check_inertia(m, com, Ic);
    EXPECT_FALSE(chk.error) << "link " << l + 1 << ": " << chk.message;
    EXPECT_EQ(chk.message, "") << "link " << l + 1;
  }
  for (int k = 0; k < c.reg.num_parameters() - c.reg.joint_terms_begin(); ++k)
    if (k % 4 != 3) EXPECT_GE(r.pi[c.reg.joint_terms_begin() + k], 0.0);
  EXPECT_LT(r.torque_difference_pct, 1.0);  // measured: 0.04 %
}

// An exciting trajectory for the PUMA: at rest at both ends, inside the limits, a condition number
// well below the random start's, and a log along it identifies every base parameter.
TEST(ArmExcitation, PumaTrajectoryExcitesAndIdentifies) {
  const PumaCase c;
  std::vector<std::pair<double, double>> lim;
  for (const auto* s : c.arm.moving()) lim.emplace_back(s->min_rad, s->max_rad);
  design::ExcitationOptions o;
  o.max_evals = 400;
  const design::ExcitationResult r = design::optimize_excitation(c.reg, c.base, lim, o);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_LE(r.condition_number, r.initial_condition_number) << r.message << " evals " << r.evaluations;
  // A 10 s log along it at 1 kHz with 1 N m noise identifies every base parameter.
  identify::ArmRecord rec;
  const int N = 10001;
  rec.q_rad.resize(N, 3), rec.tau_Nm.resize(N, 3);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, 1.0);
  const Eigen::VectorXd pi_truth = [&] {
    Eigen::VectorXd pi = c.reg.parameters(c.arm);
    for (int k = 0; k < 3; ++k) pi[c.reg.joint_terms_begin() + 4 * k + 2] = c.fr.fc[k], pi[c.reg.joint_terms_begin() + 4 * k + 3] = c.fr.offset[k];
    return pi;
  }();
  for (int k = 0; k < N; ++k) {
    Eigen::VectorXd q, qd, qdd;
    r.state(k * 1e-3, &q, &qd, &qdd);
    rec.t_s.push_back(k * 1e-3);
    rec.q_rad.row(k) = q.transpose();
    Eigen::VectorXd tau = c.reg.compute(q, qd, qdd) * pi_truth;
    for (int j = 0; j < 3; ++j) tau[j] += noise(rng);
    rec.tau_Nm.row(k) = tau.transpose();
  }
  const identify::ArmFitSummary f = identify::fit_arm(c.reg, c.base, rec, {});
  EXPECT_EQ(f.status, identify::ArmFitStatus::Solved) << f.message;
  Eigen::VectorXd q, qd, qdd;
  for (double t : {0.0, 10.0}) {
    r.state(t, &q, &qd, &qdd);
    EXPECT_LT(qd.norm(), 1e-9) << t;
    EXPECT_LT(qdd.norm(), 1e-9) << t;
  }
  for (int k = 0; k <= 1000; ++k) {
    r.state(k * 0.01, &q, &qd, &qdd);
    for (int j = 0; j < 3; ++j) {
      EXPECT_GE(q[j], lim[j].first);
      EXPECT_LE(q[j], lim[j].second);
      EXPECT_LE(std::abs(qd[j]), o.max_velocity_rad_s * (1 + 1e-9));
      EXPECT_LE(std::abs(qdd[j]), o.max_acceleration_rad_s2 * (1 + 1e-9));
    }
  }
}
