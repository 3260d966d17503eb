// tests/pipeline_simulate_test.cpp: pipeline::simulate without the CLI. Bad requests name the
// flag; a noiseless step reaches the analytic steady-state speed; quantised positions lie on the
// encoder lattice; a frequency response and its truth meta; an input CSV read through io.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "core/error.hpp"
#include "io/data/simulation_files.hpp"
#include "model/joint.hpp"
#include "pipeline/simulate.hpp"

namespace jointdyn::pipeline {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The message IsValid gives, "" when valid.
std::string invalid(const SimulateRequest& r) {
  std::string err;
  return r.IsValid(&err) ? "" : err;
}

int column(const SimulateResult& r, const std::string& name) {
  for (size_t c = 0; c < r.header.size(); ++c)
    if (r.header[c] == name) return static_cast<int>(c);
  return -1;
}

TEST(PipelineSimulate, DefaultsAreValid) {
  EXPECT_EQ(invalid(SimulateRequest{}), "");
  SimulateRequest frf;
  frf.input = "frf";
  EXPECT_EQ(invalid(frf), "");
}

TEST(PipelineSimulate, ValidationNamesTheFlag) {
  struct Case {
    const char* flag;  // how the message starts
    void (*edit)(SimulateRequest*);
  };
  const Case cases[] = {
      {"--f0/--f1:", [](SimulateRequest* r) { r->input = "frf", r->f0_hz = 5, r->f1_hz = 1; }},
      {"--f0/--f1:", [](SimulateRequest* r) { r->input = "frf", r->f0_hz = 0; }},
      {"--points:", [](SimulateRequest* r) { r->input = "frf", r->frf_points = 2; }},
      {"--frf-output torque:", [](SimulateRequest* r) { r->input = "frf", r->frf_output = "torque"; }},
      {"--noise-db:", [](SimulateRequest* r) { r->input = "frf", r->noise_magnitude_dB = -1; }},
      {"--noise-phase:", [](SimulateRequest* r) { r->input = "frf", r->noise_phase_deg = -1; }},
      {"--input step:", [](SimulateRequest* r) { r->duration_s = 1e-3, r->dt_s = 1e-2; }},
      {"--input prbs:", [](SimulateRequest* r) { r->input = "prbs", r->prbs_bit_s = 1e-7; }},
      {"--channels position,foo:", [](SimulateRequest* r) { r->channels = "position,foo"; }},
      {"--channels :", [](SimulateRequest* r) { r->channels = ""; }},
      {"--noise-position:", [](SimulateRequest* r) { r->noise_position_rad = -1; }},
      {"--noise-velocity:", [](SimulateRequest* r) { r->noise_velocity_rad_s = -1; }},
      {"--noise-current:", [](SimulateRequest* r) { r->noise_current_A = -1; }},
      {"--quantize:", [](SimulateRequest* r) { r->counts_per_rev = -1; }},
      {"--seed:", [](SimulateRequest* r) { r->seed = -1; }},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
    SimulateRequest r;
    cases[i].edit(&r);
    const std::string err = invalid(r);
    EXPECT_EQ(err.rfind(cases[i].flag, 0), 0u) << "case " << i << ": " << err;
    try {
      simulate(model::paper_joint1(), r);
      ADD_FAILURE() << "case " << i << ": no InputError";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), err) << "case " << i;
    }
  }
}

// Joint I of the paper at 12 V: omega_ss = Kt V / (B R + n Ke Kt) (n = 1), exact ZOH, no noise.
TEST(PipelineSimulate, NoiselessStepReachesTheSteadyStateSpeed) {
  const model::JointParams p = model::paper_joint1();
  SimulateRequest r;
  r.amplitude_V = 12.0;
  r.duration_s = 4.0;  // 20 mechanical time constants (tau = J R / (B R + Ke Kt) = 0.2 s)
  r.dt_s = 1e-3;
  r.channels = "velocity,current";
  const SimulateResult s = simulate(p, r);
  ASSERT_EQ(s.header, (std::vector<std::string>{"time_s", "voltage_V", "velocity_rad_s", "current_A"}));
  ASSERT_EQ(s.rows(), 4001u);
  const double B = p.total_damping_Nms_per_rad, R = p.resistance_ohm, Kt = p.torque_constant_Nm_per_A;
  const double Ke = p.back_emf_V_s_per_rad, n = p.gear_ratio;
  const double w_ss = Kt * 12.0 / (B * R + n * Ke * Kt);  // [rad/s] = 96
  EXPECT_NEAR(s.columns[2].back(), w_ss, 1e-6 * w_ss);
  EXPECT_NEAR(s.columns[3].back(), B * w_ss / Kt, 1e-6);  // current holds the damping torque
  EXPECT_DOUBLE_EQ(s.columns[2].front(), 0.0);            // from rest
  EXPECT_DOUBLE_EQ(s.columns[0][1], 1e-3);
  EXPECT_DOUBLE_EQ(s.columns[1][0], 12.0);
  // The truth is the joint as link-side totals, and the meta says how the record was made.
  EXPECT_DOUBLE_EQ(s.truth.total_inertia_kg_m2, model::link_side_totals(p).total_inertia_kg_m2);
  EXPECT_EQ(s.meta.value("input"), "step");
  EXPECT_EQ(s.meta.value("channels"), "[velocity,current]");
  EXPECT_EQ(s.meta.value("amplitude_V"), "12");
  EXPECT_EQ(s.meta.entries.back().first, "seed");
}

TEST(PipelineSimulate, QuantisedPositionsLieOnTheEncoderLattice) {
  SimulateRequest r;
  r.input = "chirp";
  r.amplitude_V = 6.0;
  r.duration_s = 0.5;
  r.dt_s = 1e-3;
  r.counts_per_rev = 4096;
  r.noise_position_rad = 1e-3;
  r.seed = 9;
  r.channels = "position";
  const SimulateResult s = simulate(model::paper_joint1(), r);
  const int c = column(s, "position_rad");
  ASSERT_GE(c, 0);
  const double q = 2 * kPi / 4096;
  size_t distinct = 0;
  for (size_t k = 0; k < s.rows(); ++k) {
    const double counts = s.columns[static_cast<size_t>(c)][k] / q;
    ASSERT_NEAR(counts, std::round(counts), 1e-6) << "row " << k;
    if (k > 0 && s.columns[static_cast<size_t>(c)][k] != s.columns[static_cast<size_t>(c)][k - 1]) ++distinct;
  }
  EXPECT_GT(distinct, 10u);  // the joint moves over many counts
  EXPECT_EQ(s.meta.value("quantize_counts_per_rev"), "4096");
  EXPECT_EQ(s.meta.value("chirp_f1_hz"), "50");
}

TEST(PipelineSimulate, FrequencyResponseIsSeededAndDescribed) {
  SimulateRequest r;
  r.input = "frf";
  r.frf_points = 7;
  r.noise_magnitude_dB = 0.5;
  r.seed = 4;
  const SimulateResult a = simulate(model::paper_joint1(), r);
  ASSERT_EQ(a.header, (std::vector<std::string>{"frequency_hz", "magnitude_db", "phase_deg"}));
  ASSERT_EQ(a.rows(), 7u);
  EXPECT_NEAR(a.columns[0].front(), 0.1, 1e-12);
  EXPECT_NEAR(a.columns[0].back(), 50.0, 1e-9);
  EXPECT_EQ(simulate(model::paper_joint1(), r).columns, a.columns);  // same seed, same record
  r.seed = 5;
  EXPECT_NE(simulate(model::paper_joint1(), r).columns[1], a.columns[1]);
  EXPECT_EQ(a.meta.value("points"), "7");
  EXPECT_EQ(a.meta.value("output"), "position");
  EXPECT_EQ(a.meta.value("channels"), "");  // a time-record key
}

TEST(PipelineSimulate, InputCsvThroughIo) {
  const std::string path = testing::TempDir() + "pipeline_simulate_input.csv";
  std::ofstream(path) << "time,voltage\n0,1\n0.01,2\n0.03,-1\n";
  SimulateRequest r;
  r.input = path;
  const SimulateResult s = simulate(model::paper_joint1(), r);
  EXPECT_EQ(s.columns[0], (std::vector<double>{0, 0.01, 0.03}));
  EXPECT_EQ(s.columns[1], (std::vector<double>{1, 2, -1}));
  EXPECT_EQ(s.meta.value("input"), path);
  std::ofstream(path) << "time_s,voltage_V\n0,1\n0.01,2\n0.01,3\n";
  try {
    simulate(model::paper_joint1(), r);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), path + ":4");
  }
  std::remove(path.c_str());
}

TEST(PipelineSimulate, FilesAsSimulateWritesThem) {
  SimulateRequest r;
  r.duration_s = 2e-3;
  r.dt_s = 1e-3;
  const SimulateResult s = simulate(model::paper_joint1(), r);
  const std::string csv = io::simulation_csv(s.header, s.columns);
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "time_s,voltage_V,position_rad,current_A");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4);
  const std::string truth = io::simulation_truth_yaml(s.truth, "a.csv", "configs/paper_joint1.yaml", s.meta);
  EXPECT_NE(truth.find("joint:\n  name: \"I\"\n"), std::string::npos) << truth;
  EXPECT_NE(truth.find("meta:\n  data: \"a.csv\"\n  model_config: \"configs/paper_joint1.yaml\"\n  input: step\n"),
            std::string::npos)
      << truth;
  EXPECT_EQ(truth.substr(truth.size() - 10), "  seed: 1\n");
}

}  // namespace
}  // namespace jointdyn::pipeline
