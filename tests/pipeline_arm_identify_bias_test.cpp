// Arm identification without noise (issue 25): what is left of the truth's error when the log has
// none. A synthetic PUMA log (tests/arm_log_util.hpp, exact inverse dynamics) gives every base
// parameter within 0.2 sigma of a 1 N m log's; a log of the coupled simulation under a continuous
// loop within 0.5 %. The same simulation under a 1 kHz sampled loop gives the rotors about 5 % low:
// its voltage is held over each period and the current (L/R = 0.28 ms) settles inside it, so the
// current logged at the loop instants is not the period's mean, which the positions integrate; the
// error falls as the period squared (2 kHz: 1.5 %). That is the log's, not the processing's.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "arm_log_util.hpp"
#include "identify/arm_fit.hpp"
#include "io/config/arm_config.hpp"
#include "model/arm_base_parameters.hpp"
#include "model/arm_dynamics.hpp"
#include "model/arm_regressor.hpp"
#include "pipeline/arm_identify.hpp"
#include "pipeline/arm_simulation.hpp"

using namespace jointdyn;

namespace {

// |theta - truth| <= rel |truth| + abs, abs in the parameter's SI unit (kg, kg m, kg m^2,
// N m s/rad, N m).
void expect_every_base_parameter_near(const model::BaseParameters& base, const Eigen::VectorXd& theta,
                                      const Eigen::VectorXd& truth, double rel, double abs, const std::string& what) {
  ASSERT_EQ(theta.size(), truth.size());
  double worst_rel = 0.0, worst_abs = 0.0;
  for (int i = 0; i < base.count(); ++i) {
    const double e = std::abs(theta[i] - truth[i]);
    EXPECT_LE(e, rel * std::abs(truth[i]) + abs) << what << ": " << base.combinations[static_cast<size_t>(i)] << " = "
                                                 << theta[i] << " against " << truth[i];
    if (std::abs(truth[i]) > 0.01) worst_rel = std::max(worst_rel, e / std::abs(truth[i]));
    else worst_abs = std::max(worst_abs, e);
  }
  ::testing::Test::RecordProperty(what + "_worst_relative_error", std::to_string(worst_rel));
  ::testing::Test::RecordProperty(what + "_worst_error_of_those_below_0.01", std::to_string(worst_abs));
  std::printf("%s: worst relative error %.3g (|truth| > 0.01), worst error of the others %.3g\n", what.c_str(), worst_rel, worst_abs);
}

}  // namespace

// The synthetic PUMA log without noise, encoder steps or logger faults: every base parameter's
// error (the processing's alone: filters, differentiation, decimation, the Coulomb sign at
// reversals) below 0.2 of its sigma from the coverage test's log (same motion, 1 N m noise, the
// logger's faults and 2e-5 rad encoder steps), so that the 2-sigma coverage is the noise's.
// Measured: 0.05 sigma at worst.
TEST(ArmFitNoiseFree, SyntheticPumaLogGivesEveryBaseParameter) {
  const model::ArmModel arm = io::load_arm_config("configs/puma560.yaml").arm;
  const model::ArmRegressor reg(arm);
  const model::BaseParameters base = model::base_parameters(reg, arm);
  Eigen::VectorXd pi = reg.parameters(arm);
  test::ArmFriction fr;
  fr.fv.resize(3), fr.fc = Eigen::Vector3d(2.0, 3.0, 1.5), fr.offset = Eigen::Vector3d(0.5, -1.0, 0.3);
  for (int k = 0; k < 3; ++k) {
    const int c = reg.joint_terms_begin() + 4 * k;
    fr.fv[k] = pi[c + 1], pi[c + 2] = fr.fc[k], pi[c + 3] = fr.offset[k];
  }
  const Eigen::VectorXd truth = base.base_of(pi);
  const model::ArmDynamics dyn(arm);
  test::ArmLogOptions lo;
  lo.duration_s = 10.0;
  lo.noise_Nm = 1.0;
  const identify::ArmFitSummary noisy = identify::fit_arm(reg, base, test::synthetic_arm_log(dyn, fr, lo), {});
  ASSERT_EQ(noisy.status, identify::ArmFitStatus::Solved) << noisy.message;
  lo.noise_Nm = 0.0, lo.quantum_rad = 0.0, lo.logger_faults = false;
  const identify::ArmFitSummary f = identify::fit_arm(reg, base, test::synthetic_arm_log(dyn, fr, lo), {});
  ASSERT_EQ(f.status, identify::ArmFitStatus::Solved) << f.message;
  double worst = 0.0;
  for (int i = 0; i < base.count(); ++i) {
    const double r = std::abs(f.theta[i] - truth[i]) / noisy.stddev[i];
    EXPECT_LT(r, 0.2) << base.combinations[static_cast<size_t>(i)] << " = " << f.theta[i] << " against " << truth[i]
                      << ", sigma at 1 N m " << noisy.stddev[i];
    worst = std::max(worst, r);
  }
  ::testing::Test::RecordProperty("worst_error_in_sigmas", std::to_string(worst));
  std::printf("noise-free synthetic PUMA log: worst error %.3g sigma (of the 1 N m log)\n", worst);
  // The residual is the processing's alone (measured: 3e-3 N m rms at most, joint 2, whose Coulomb
  // friction's sign the filtered q' gets a sample early or late at some reversals).
  for (const auto& j : f.joints) EXPECT_LT(j.rms_error_Nm, 1e-2);
}

namespace {

const std::string kRe40 = "configs/puma560_re40.yaml";

// The coupled simulation of configs/puma560_re40.yaml along an exciting trajectory (5 s), logged
// as the README's walk-through logs it (positions, velocities, motor currents), then fitted.
pipeline::ArmFitRun fit_simulated_log(double sample_rate_hz, const std::string& name) {
  static const std::string trajectory = [] {
    pipeline::ArmExciteRequest e;
    e.config = kRe40;
    e.options.max_evals = 60;  // any trajectory that excites every base parameter will do
    e.duration_s = 5.0;        // one period of 0.2 Hz
    const std::string p = ::testing::TempDir() + "/re40_excite.csv";
    std::ofstream(p) << pipeline::arm_excite_csv(pipeline::excite_arm(e));
    return p;
  }();
  pipeline::ArmSimulateRequest s;
  s.trajectory = trajectory;
  s.duration_s = 5.0;
  s.sample_rate_hz = sample_rate_hz;
  const pipeline::ArmSimulateResult sim = pipeline::simulate_arm(io::load_arm_config(kRe40), s);
  EXPECT_TRUE(sim.ok()) << sim.message;
  const std::string log = ::testing::TempDir() + "/" + name;
  std::ofstream(log) << pipeline::arm_simulation_csv(sim);
  pipeline::ArmFitRequest r;
  r.config = kRe40;
  r.data = {log};
  return pipeline::fit_arm_config(r);
}

double relative_error(const pipeline::ArmFitRun& run, const std::string& name) {
  for (int i = 0; i < run.base.count(); ++i)
    if (run.base.names[static_cast<size_t>(i)] == name) return run.fit.theta[i] / run.prior[i] - 1.0;
  ADD_FAILURE() << "no base parameter " << name;
  return NAN;
}

}  // namespace

// A continuous loop: the logged current is the torque's at each instant and the motion's; every
// base parameter within 0.5 % + 5e-3 (SI: N m for the friction terms, whose truth is mostly 0) of
// the config's (measured on this 5 s log: 0.07 % and 1.8e-3 at worst; on the README's 10 s log
// joint3's rotor 0.20449 against 0.20448).
TEST(ArmFitNoiseFree, CoupledSimulationUnderAContinuousLoopGivesEveryBaseParameter) {
  const pipeline::ArmFitRun run = fit_simulated_log(0.0, "re40_continuous.csv");
  ASSERT_EQ(run.fit.status, identify::ArmFitStatus::Solved) << run.fit.message;
  expect_every_base_parameter_near(run.base, run.fit.theta, run.prior, 5e-3, 5e-3, "continuous_loop");
}

// A 1 kHz sampled loop: the rotors come out low by about 5 % (measured: joint3's -5.3 %; -5.5 % on
// the README's 10 s log); at 2 kHz by 1.4 % (the error goes as the period squared).
TEST(ArmFitNoiseFree, SampledLoopsCurrentAtTheLoopInstantsBiasesTheRotors) {
  const pipeline::ArmFitRun at1k = fit_simulated_log(1000.0, "re40_1khz.csv");
  ASSERT_EQ(at1k.fit.status, identify::ArmFitStatus::Solved) << at1k.fit.message;
  const double e1 = relative_error(at1k, "joint3.Ia");
  EXPECT_LT(e1, -0.04);
  EXPECT_GT(e1, -0.07);
  const pipeline::ArmFitRun at5k = fit_simulated_log(2000.0, "re40_2khz.csv");
  const double e5 = relative_error(at5k, "joint3.Ia");
  std::printf("joint3.Ia: %.4g at 1 kHz, %.4g at 2 kHz\n", e1, e5);
  EXPECT_LT(std::abs(e5), 0.02) << "1 kHz: " << e1;
  EXPECT_GT(std::abs(e1), 3.0 * std::abs(e5));  // the period squared: 4
}
