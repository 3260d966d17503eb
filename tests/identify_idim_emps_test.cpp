// tests/identify_idim_emps_test.cpp: IDIM-LS on the real EMPS recordings (Janot, Gautier, Brunot
// 2019) against the published reference values (../shared/data/real/emps/README.md). Skipped,
// with a message, when the recordings are absent.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "identify/mechanical.hpp"

namespace jointdyn::identify {
namespace {

constexpr double kGtau = 35.15065188248547;  // N/V, drive gain stored in the MAT files

std::string emps_path(const std::string& file) { return std::string(JOINTDYN_REAL_DATA_DIR) + "/emps/" + file; }

// Columns t_s, qm_m, qg_m, vir_V[, pulses_N]; a minimal reader (the io reader is tested elsewhere).
bool read_emps(const std::string& path, MechanicalRecord* r) {
  std::ifstream in(path);
  if (!in) return false;
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string c[4];
    for (auto& f : c) std::getline(ss, f, ',');
    r->t_s.push_back(std::strtod(c[0].c_str(), nullptr));
    r->position.push_back(std::strtod(c[1].c_str(), nullptr));
    r->input.push_back(std::strtod(c[3].c_str(), nullptr));
  }
  return !r->t_s.empty();
}

// The published procedure: Butterworth order 4 at 100 Hz, filtfilt, central differences,
// decimation by 10.
IdimOptions published_options() {
  IdimOptions o;
  o.input_gain = kGtau;
  o.filter_order = 4;
  o.cutoff_Hz = 100.0;
  o.decimation = 10;
  return o;
}

class EmpsData : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::ifstream(emps_path("emps_train.csv")).good())
      GTEST_SKIP() << "EMPS recordings not found at " << emps_path("emps_train.csv")
                   << " (JOINTDYN_REAL_DATA_DIR); this test needs ../shared/data/real/emps/";
    // Present but unreadable is a failure, not a skip.
    ASSERT_TRUE(read_emps(emps_path("emps_train.csv"), &train_)) << emps_path("emps_train.csv") << " has no rows";
  }
  MechanicalRecord train_;
};

TEST_F(EmpsData, IdimLsReproducesThePublishedEstimates) {
  const IdimSummary s = fit_idim(train_, published_options());
  ASSERT_EQ(s.status, IdimStatus::Solved) << s.message;
  ASSERT_EQ(s.names, (std::vector<std::string>{"J", "B", "Fc", "offset"}));
  // Published: M 95.1089 (0.1085), Fv 203.5034 (1.1460), Fc 20.3935 (0.1012), OF -3.1648 (0.0444).
  EXPECT_NEAR(s.theta(0), 95.1089, 0.01 * 95.1089);
  EXPECT_NEAR(s.theta(1), 203.50, 0.02 * 203.50);
  EXPECT_NEAR(s.theta(2), 20.39, 0.02 * 20.39);
  EXPECT_NEAR(s.theta(3), -3.165, 0.05 * 3.165);
  // Standard deviations of the same order as published (sigma (X'X)^-1/2).
  const double ref_std[4] = {0.1085, 1.1460, 0.1012, 0.0444};
  for (int i = 0; i < 4; ++i) {
    EXPECT_GT(s.stddev(i), 0.5 * ref_std[i]) << s.names[static_cast<size_t>(i)];
    EXPECT_LT(s.stddev(i), 2.0 * ref_std[i]) << s.names[static_cast<size_t>(i)];
  }
  EXPECT_NEAR(s.relative_error_pct, 4.08, 0.5);   // published 4.08 %
  EXPECT_NEAR(s.condition_number, 25.99, 2.0);    // published 25.99
  std::cout << "EMPS IDIM-LS: " << s.BriefReport() << "\n";
}

TEST_F(EmpsData, CrossValidationOnThePulsesRecord) {
  MechanicalRecord pulses;
  ASSERT_TRUE(read_emps(emps_path("emps_test_pulses.csv"), &pulses)) << emps_path("emps_test_pulses.csv");
  const IdimSummary s = fit_idim(train_, published_options());
  ASSERT_EQ(s.status, IdimStatus::Solved) << s.message;
  const IdimPrediction p = predict_idim(pulses, published_options(), s.theta);
  ASSERT_EQ(p.status, IdimStatus::Solved) << p.message;
  EXPECT_LE(p.relative_error_pct, 6.5);  // acceptance; published 5.98 %
  EXPECT_GT(p.relative_error_pct, 4.0);  // the pulses are not in the model: worse than on train
  std::cout << "EMPS pulses: relative error " << p.relative_error_pct << " %, fit " << p.fit_pct << " %\n";
}

TEST_F(EmpsData, AsymmetricFrictionVariant) {
  IdimOptions o = published_options();
  o.terms.asymmetric = true;
  o.terms.offset = false;
  const IdimSummary s = fit_idim(train_, o);
  ASSERT_EQ(s.status, IdimStatus::Solved) << s.message;
  // Published: M 95.1540, Fv+ 166.7061, Fc+ 20.1440, Fv- 240.4236, Fc- 20.6277, rel. err. 3.11 %.
  const double ref[5] = {95.1540, 166.7061, 20.1440, 240.4236, 20.6277};
  for (int i = 0; i < 5; ++i)
    EXPECT_NEAR(s.theta(i), ref[i], 0.03 * ref[i]) << s.names[static_cast<size_t>(i)];
  EXPECT_NEAR(s.relative_error_pct, 3.11, 0.5);
  std::cout << "EMPS asymmetric: " << s.BriefReport() << "\n";
}

}  // namespace
}  // namespace jointdyn::identify

namespace jointdyn::identify {
namespace {
// Published closed-loop simulation with the IDIM-LS values: position error 0.0138 % (train),
// 0.0080 % (pulses); force 5.85 % / 8.94 %. Our loop is a discrete re-implementation of the
// benchmark's Simulink model, so the bounds are looser than the published figures.
TEST_F(EmpsData, ClosedLoopSimulationTracksThePosition) {
  std::vector<double> qg;
  {
    std::ifstream in(emps_path("emps_train.csv"));
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
      std::stringstream ss(line);
      std::string c[3];
      for (auto& f : c) std::getline(ss, f, ',');
      qg.push_back(std::strtod(c[2].c_str(), nullptr));
    }
  }
  const IdimSummary s = fit_idim(train_, published_options());
  ASSERT_EQ(s.status, IdimStatus::Solved);
  const PositionLoop loop{160.18, 243.45, 10.0};
  const auto sim = simulate_closed_loop(IdimOptions{}.terms, s.theta, kGtau, loop, train_.t_s, qg, train_.position[0]);
  std::vector<double> force(train_.input.size()), force_sim(train_.input.size());
  for (size_t k = 0; k < force.size(); ++k) {
    force[k] = kGtau * train_.input[k];
    force_sim[k] = kGtau * sim.input[k];
  }
  const double pos_err = relative_error_pct(train_.position, sim.position);
  const double force_err = relative_error_pct(force, force_sim);
  std::cout << "EMPS closed loop (train): position " << pos_err << " %, force " << force_err << " %\n";
  EXPECT_LT(pos_err, 0.05);    // published 0.0138 %
  EXPECT_LT(force_err, 8.0);   // published 5.85 %
  EXPECT_GT(force_err, 3.0);   // the model is not the plant: some force error must remain
}
}  // namespace
}  // namespace jointdyn::identify
