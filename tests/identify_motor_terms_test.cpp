// tests/identify_motor_terms_test.cpp: the motor terms of the voltage-driven fit (issue 11):
// Coulomb friction held per sample, voltage offset, dead zone and the whole-sample input delay,
// recovered from synthetic truth on records that look like sensors (rests at both ends, an
// encoder's counts, ADC-like current noise); and the terms at zero reduce to the linear model.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "identify/excitation.hpp"
#include "identify/fit.hpp"
#include "identify/record_cost.hpp"
#include "model/joint.hpp"

namespace jointdyn::identify {
namespace {

//! Paper joint I driven by a PRBS of +-6 V between rests (0 V) of 0.3 s at each end, 1 kHz,
//! position from a 4096-count encoder, current with 2 mA noise on a 5 mA ADC step.
Measurement sensor_record(const analysis::SimulateOptions& plant, unsigned seed, double amplitude_V = 6.0,
                          InputKind kind = InputKind::Prbs) {
  const model::JointParams p = model::paper_joint1(0.002);
  ExcitationOptions e;
  e.kind = kind;
  e.chirp_f0_hz = 0.5;
  e.chirp_f1_hz = 20.0;
  e.duration_s = 2.4;
  e.dt_s = 1e-3;
  e.amplitude_V = amplitude_V;
  e.prbs_bit_s = 0.04;
  const auto t = time_grid(e.duration_s, e.dt_s);
  std::vector<double> V = excitation(t, e);
  for (size_t k = 0; k < t.size(); ++k)
    if (t[k] < 0.3 || t[k] > 2.1) V[k] = 0.0;
  SensorOptions s;
  s.current = true;
  s.counts_per_rev = 4096;
  s.current_noise_A = 2e-3;
  s.seed = seed;
  Measurement m = synthesize(p, t, V, s, plant);
  for (double& i : m.current_A) i = 5e-3 * std::round(i / 5e-3);
  // The sensors' levels (the quantization floors D^2/12 included), as a datasheet gives them.
  m.position_noise_rad = 2 * M_PI / 4096 / std::sqrt(12.0);
  m.current_noise_A = std::sqrt(4e-6 + 25e-6 / 12.0);
  return m;
}

void expect_recovered(double value, double stddev, double truth, const char* what) {
  const double err = std::abs(value - truth);
  EXPECT_TRUE(err <= 0.01 * std::abs(truth) || err <= 3 * stddev)
      << what << " = " << value << " +- " << stddev << ", truth " << truth;
}

const MotorTermFit* term(const FitSummary& s, const char* name) {
  for (const auto& t : s.motor_terms)
    if (t.name == name) return &t;
  return nullptr;
}

TEST(IdentifyMotorTerms, FrictionOffsetAndDelayRecoveredFromSensorLikeRecord) {
  analysis::SimulateOptions plant;
  plant.coulomb_Nm = 0.02;        // about 8 % of the stall torque Kt 6 V / R
  plant.voltage_offset_V = 0.3;
  plant.input_delay_samples = 3;
  const Measurement m = sensor_record(plant, 7);
  FitOptions o;
  o.estimate_motor_terms = {true, true, false};
  o.max_input_delay_samples = 5;
  const FitSummary s = fit({m}, o);
  ASSERT_NE(s.status, FitStatus::NumericalFailure) << s.message;
  EXPECT_TRUE(s.all_identifiable) << s.message;
  EXPECT_EQ(s.delay.samples, 3);
  EXPECT_TRUE(s.delay.identifiable) << s.delay.stddev_samples;
  EXPECT_LT(s.delay.stddev_samples, 0.5);
  const model::Lumped<double> truth = model::lump(model::paper_joint1(0.002));
  const double tv[kNumParams] = {truth.J, truth.B, truth.R, truth.L, truth.Kt, truth.Kb};
  for (int i = 0; i < kNumParams; ++i)
    if (i != kKe) expect_recovered(s.params[i], s.stddev[i], tv[i], param_name(i));
  const MotorTermFit* fc = term(s, "Fc");
  const MotorTermFit* off = term(s, "offset");
  ASSERT_TRUE(fc && off);
  ASSERT_TRUE(fc->identifiable && off->identifiable);
  expect_recovered(fc->value, fc->stddev, 0.02, "Fc");
  expect_recovered(off->value, off->stddev, 0.3, "offset");
  EXPECT_GT(fc->stddev, 0.0);
  EXPECT_EQ(fc->unit, "N m");
  EXPECT_EQ(off->unit, "V");
  // Without the terms the same record fits far worse: the reduced chi^2 says so.
  const FitSummary lin = fit({m}, FitOptions{});
  EXPECT_GT(lin.reduced_chi2, 5 * s.reduced_chi2);
  EXPECT_LT(s.reduced_chi2, 2.0);
}

// The residual noise levels (levels not given) come from the fitted model, offset included: they
// were once taken from a simulation without the motor terms, so a 0.3 V offset made the current
// residuals look 0.3 V / R off (a level 50x the noise, reduced chi^2 1e-4, the first samples called
// outliers; the UNDCMotor record without its means removed showed it).
TEST(IdentifyMotorTerms, ResidualNoiseLevelsIncludeTheFittedOffset) {
  analysis::SimulateOptions plant;
  plant.voltage_offset_V = 0.3;
  Measurement m = sensor_record(plant, 5);
  m.position_noise_rad = std::numeric_limits<double>::quiet_NaN();  // from the residuals
  m.current_noise_A = std::numeric_limits<double>::quiet_NaN();
  FitOptions o;
  o.estimate_motor_terms = {false, true, false};
  const FitSummary s = fit({m}, o);
  ASSERT_NE(s.status, FitStatus::NumericalFailure) << s.message;
  const MotorTermFit* off = term(s, "offset");
  ASSERT_TRUE(off && off->identifiable);
  expect_recovered(off->value, off->stddev, 0.3, "offset");
  EXPECT_TRUE(s.outliers.empty()) << s.outliers.size() << " channel(s) with outliers";
  EXPECT_GT(s.reduced_chi2, 0.7);
  EXPECT_LT(s.reduced_chi2, 1.4);
  ASSERT_EQ(s.records.size(), 1u);
  const double current_level = std::sqrt(4e-6 + 25e-6 / 12.0);  // 2 mA noise on a 5 mA ADC step
  bool seen = false;
  for (const auto& cf : s.records[0].channels)
    if (cf.channel == "current") {
      seen = true;
      EXPECT_EQ(cf.noise_source, NoiseSource::Residual);
      EXPECT_NEAR(cf.noise, current_level, 0.1 * current_level);
    }
  EXPECT_TRUE(seen);
}

TEST(IdentifyMotorTerms, DeadZoneRecoveredWithGivenDelay) {
  analysis::SimulateOptions plant;
  plant.deadzone_V = 0.8;
  plant.input_delay_samples = 2;
  // A chirp: its voltage sweeps through the dead zone (a binary PRBS only sees |V| = 4 V, where
  // the dead zone is nearly a change of gain, and the fit rightly calls it not identifiable).
  const Measurement m = sensor_record(plant, 11, 4.0, InputKind::Chirp);
  FitOptions o;
  o.estimate_motor_terms = {false, false, true};
  o.input_delay_samples = 2;
  const FitSummary s = fit({m}, o);
  ASSERT_NE(s.status, FitStatus::NumericalFailure) << s.message;
  const MotorTermFit* dz = term(s, "deadzone");
  ASSERT_TRUE(dz);
  ASSERT_TRUE(dz->identifiable);
  expect_recovered(dz->value, dz->stddev, 0.8, "deadzone");
  EXPECT_EQ(s.delay.samples, 2);
  EXPECT_FALSE(s.delay.estimated);
}

TEST(IdentifyMotorTerms, ZeroTermsOnTheNonlinearPathEqualTheLinearCost) {
  const Measurement m = sensor_record({}, 3);
  std::vector<internal::ChannelData> ch{{0, &m.position_rad, 4e-4}, {2, &m.current_A, 3e-3}};
  internal::MotorModel mm;
  mm.on = true;
  mm.coulomb = true;
  mm.deadzone = true;
  internal::RecordCost lin(m, ch, true, 1.0, internal::Robust{}, true, internal::Residuals::Compressed);
  internal::RecordCost mot(m, ch, true, 1.0, internal::Robust{}, true, internal::Residuals::Compressed, mm);
  double theta[6] = {std::log(0.0011), std::log(0.0018), std::log(2.4), std::log(0.0042), std::log(0.098), 0.0};
  double extra[6] = {0, 0, 0, 0, 0, 0};
  double terms[3] = {0, 0, 0};
  const double* par[3] = {theta, extra, terms};
  std::vector<double> r1(static_cast<size_t>(lin.num_residuals())), r2(static_cast<size_t>(mot.num_residuals()));
  ASSERT_TRUE(lin.Evaluate(par, r1.data(), nullptr));
  ASSERT_TRUE(mot.Evaluate(par, r2.data(), nullptr));
  double c1 = 0, c2 = 0;
  for (double v : r1) c1 += v * v;
  for (double v : r2) c2 += v * v;
  EXPECT_NEAR(c2, c1, 1e-12 * c1);
  // With Jacobians: the theta columns' normal matrix is the same; Fc's column is not zero.
  std::vector<double> j0a(r1.size() * 6), j1a(r1.size() * 6), j0b(r2.size() * 6), j1b(r2.size() * 6), j2b(r2.size() * 3);
  double* ja[2] = {j0a.data(), j1a.data()};
  double* jb[3] = {j0b.data(), j1b.data(), j2b.data()};
  ASSERT_TRUE(lin.Evaluate(par, r1.data(), ja));
  ASSERT_TRUE(mot.Evaluate(par, r2.data(), jb));
  for (int a = 0; a < 5; ++a) {
    double na = 0, nb = 0;
    for (size_t k = 0; k < r1.size(); ++k) na += j0a[k * 6 + a] * j0a[k * 6 + a];
    for (size_t k = 0; k < r2.size(); ++k) nb += j0b[k * 6 + a] * j0b[k * 6 + a];
    EXPECT_NEAR(nb, na, 1e-8 * na) << "column " << a;
  }
  double nfc = 0;
  for (size_t k = 0; k < r2.size(); ++k) nfc += j2b[k * 3] * j2b[k * 3];
  EXPECT_GT(nfc, 0.0);
}

TEST(IdentifyMotorTerms, BadOptionsAreRefused) {
  FitOptions o;
  std::string err;
  o.input_delay_samples = -1;
  EXPECT_FALSE(o.IsValid(&err));
  EXPECT_NE(err.find("input_delay_samples"), std::string::npos) << err;
  o = FitOptions{};
  o.max_input_delay_samples = kMaxInputDelaySamples + 1;
  EXPECT_FALSE(o.IsValid(&err));
  o = FitOptions{};
  o.motor_terms_given[kFc] = -0.1;
  EXPECT_FALSE(o.IsValid(&err));
  EXPECT_NE(err.find("Fc"), std::string::npos) << err;
}

}  // namespace
}  // namespace jointdyn::identify
