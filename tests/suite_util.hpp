// tests/suite_util.hpp: synthetic suite datasets for the bench tests: a record of a known joint
// (exact ZOH simulation by analysis::simulate, seeded white noise), written as a measurement CSV
// with its truth file beside it.
#pragma once
#include <fstream>
#include <random>
#include <string>

#include "analysis/simulate.hpp"
#include "io/writers/joint_writer.hpp"
#include "io/data/suite_results.hpp"
#include "io/text/text.hpp"
#include "model/joint.hpp"

namespace jointdyn::test {

struct SyntheticDataset {
  std::string id;
  model::JointParams joint;
  double duration_s = 1.0;
  double dt_s = 5e-4;
  double amplitude_V = 6.0;
  double position_noise_rad = 1e-4;
  double current_noise_A = 1e-3;
  bool current = true;
  unsigned seed = 1;
  double tolerance_rel = 0.05;  //!< written to the truth file's bench: section (NaN: none)
  bool truth = true;
};

inline model::JointParams joint_of(double J, double B, double R = 2.5, double L = 0.004, double Kt = 0.1) {
  model::JointParams p;
  p.total_inertia_kg_m2 = J;
  p.total_damping_Nms_per_rad = B;
  p.resistance_ohm = R;
  p.inductance_H = L;
  p.torque_constant_Nm_per_A = Kt;
  p.back_emf_V_s_per_rad = Kt;
  return p;
}

//! Write DIR/<id>.csv (time_s, voltage_V, position_rad[, current_A]) and DIR/<id>.truth.yaml.
//! The input is a random binary sequence of +-amplitude with 20 ms bits (seeded).
inline void write_dataset(const std::string& dir, const SyntheticDataset& d) {
  std::mt19937 rng(d.seed);
  const size_t n = static_cast<size_t>(d.duration_s / d.dt_s + 0.5) + 1;
  std::vector<double> t(n), u(n);
  const size_t bit = static_cast<size_t>(0.02 / d.dt_s + 0.5);
  double level = d.amplitude_V;
  for (size_t k = 0; k < n; ++k) {
    t[k] = static_cast<double>(k) * d.dt_s;
    if (k % bit == 0) level = (rng() & 1u) ? d.amplitude_V : -d.amplitude_V;
    u[k] = level;
  }
  const analysis::Trajectory x = analysis::simulate(model::lump(d.joint), t, u);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::ofstream out(dir + "/" + d.id + ".csv");
  out << "time_s,voltage_V,position_rad" << (d.current ? ",current_A" : "") << "\n";
  for (size_t k = 0; k < n; ++k) {
    out << io::format_double(t[k]) << "," << io::format_double(u[k]) << ","
        << io::format_double(x.position_rad[k] + d.position_noise_rad * noise(rng));
    if (d.current) out << "," << io::format_double(x.current_A[k] + d.current_noise_A * noise(rng));
    out << "\n";
  }
  if (!d.truth) return;
  std::ofstream tr(dir + "/" + d.id + ".truth.yaml");
  tr << "joint:\n" << io::joint_yaml(d.joint);
  if (d.tolerance_rel == d.tolerance_rel) tr << "bench:\n  tolerance_rel: " << io::format_double(d.tolerance_rel) << "\n";
}

//! Five small datasets of different joints (paper joint I and neighbours), 2001 samples each.
inline std::vector<SyntheticDataset> small_suite() {
  std::vector<SyntheticDataset> s;
  const double Js[] = {0.001, 0.0015, 0.0008, 0.0012, 0.002};
  const double Bs[] = {0.001, 0.002, 0.0005, 0.004, 0.001};
  const char* ids[] = {"joint_a", "joint_b", "joint_c", "joint_d", "joint_e"};
  for (int i = 0; i < 5; ++i) {
    SyntheticDataset d;
    d.id = ids[i];
    d.joint = joint_of(Js[i], Bs[i]);
    d.seed = 11u + static_cast<unsigned>(i);
    s.push_back(d);
  }
  return s;
}

//! A plausible result row (every column set), for the results-file and baseline tests.
inline io::SuiteRow sample_row(const std::string& id) {
  io::SuiteRow r;
  r.id = id;
  r.data = "data/" + id + ".csv";
  r.samples = 2001;
  r.status = "converged";
  r.fit_position_pct = 99.5;
  r.fit_current_pct = 97.25;
  r.max_rel_error = 0.01;
  r.max_rel_error_param = "L";
  r.tolerance_rel = 0.05;
  r.truth_check = "pass";
  r.identifiable = "yes";
  r.iterations = 12;
  r.starts = 1;
  r.reduced_chi2 = 1.0123456789012345;
  r.termination = "CONVERGENCE";
  r.J = 0.001;
  r.B = 1.0000000000000002e-3;
  r.R = 2.5;
  r.L = 0.004;
  r.Kt = 0.1;
  r.Ke = 0.1;
  r.time_s = 0.5;
  return r;
}

}  // namespace jointdyn::test
