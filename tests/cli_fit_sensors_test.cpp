// tests/cli_fit_sensors_test.cpp: `jointdyn fit` on records as sensors write them (issue 11): a
// time column in ms, integer encoder counts, current in ADC steps (mA), rests before and after,
// a glitch; mapped by a config's data: block. Plus the unit slips a new user makes (ms written as
// s, mA as A: warnings, exit 0) and `jointdyn fit RECORD.csv` where a config may stand.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "cli_util.hpp"
#include "identify/excitation.hpp"
#include "model/joint.hpp"

namespace jointdyn::test {
namespace {

using json = nlohmann::json;
constexpr int kCounts = 2000;
constexpr double kAdcStep_mA = 5.0;

// The heavy joint of datasets/heavy_* (J 0.05, B 0.5, R 1.2, L 0.01, Kt = Ke 0.5).
const double kTruth[] = {0.05, 0.5, 1.2, 0.01, 0.5};
const char* const kNames[] = {"J", "B", "R", "L", "Kt"};

struct Samples {
  std::vector<double> t_s, u_V;
  std::vector<long> counts;
  std::vector<long> adc;  //!< current in ADC steps of kAdcStep_mA
};

// Rest 0.2 s, PRBS +-12 V, rest 0.2 s at 1 kHz: 2 400 samples; a glitch of +400 steps (2 A) in
// the current at sample 900 (file line 902 below a header).
Samples sensor_samples() {
  model::JointParams p;
  p.total_inertia_kg_m2 = kTruth[0];
  p.total_damping_Nms_per_rad = kTruth[1];
  p.resistance_ohm = kTruth[2];
  p.inductance_H = kTruth[3];
  p.torque_constant_Nm_per_A = p.back_emf_V_s_per_rad = kTruth[4];
  identify::ExcitationOptions e;
  e.kind = identify::InputKind::Prbs;
  e.amplitude_V = 12;
  e.dt_s = 1e-3;
  e.duration_s = 2.399;
  e.prbs_bit_s = 0.03;
  const auto t = identify::time_grid(e.duration_s, e.dt_s);
  std::vector<double> u = identify::excitation(t, e);
  for (size_t k = 0; k < t.size(); ++k)
    if (t[k] < 0.2 || t[k] >= 2.2) u[k] = 0;
  const identify::Measurement m = identify::synthesize(p, t, u, identify::SensorOptions{});
  std::mt19937 rng(5);
  std::normal_distribution<double> g(0, 1);
  Samples s;
  s.t_s = t;
  s.u_V = u;
  for (size_t k = 0; k < t.size(); ++k) {
    s.counts.push_back(static_cast<long>(std::floor(m.position_rad[k] / (2 * M_PI / kCounts) + 0.3)));
    s.adc.push_back(std::lround((1e3 * m.current_A[k] + 10.0 * g(rng)) / kAdcStep_mA));
  }
  s.adc[900] += 400;
  return s;
}

// One CSV: header, then rows of time (times time_scale), voltage, position, current (in A times
// current_scale, or in ADC-step mA when adc_mA).
std::string csv(const Samples& s, const std::string& header, double time_scale, bool counts, double current_scale) {
  std::string out = header + "\n";
  char b[160];
  for (size_t k = 0; k < s.t_s.size(); ++k) {
    const double q = counts ? static_cast<double>(s.counts[k]) : static_cast<double>(s.counts[k]) * 2 * M_PI / kCounts;
    const double i_mA = static_cast<double>(s.adc[k]) * kAdcStep_mA;
    std::snprintf(b, sizeof b, "%.10g,%.10g,%.10g,%.10g\n", s.t_s[k] * time_scale, s.u_V[k], q,
                  i_mA * 1e-3 * current_scale);
    out += b;
  }
  return out;
}

json run_json(const std::string& args, RunResult* raw = nullptr) {
  const RunResult r = run_jointdyn(args + " --format json -q");
  if (raw) *raw = r;
  EXPECT_EQ(r.exit_code, 0) << args << "\n" << r.err;
  try {
    return json::parse(r.out);
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not JSON: " << e.what() << "\n" << r.out.substr(0, 500);
    return json::object();
  }
}

std::string all_warnings(const json& j) {
  std::string w;
  for (const auto& x : j["warnings"]) w += x.get<std::string>() + "\n";
  return w;
}

TEST(CliFitSensors, CountsAdcStepsMsAndAGlitchThroughAConfig) {
  const Samples s = sensor_samples();
  const std::string rec = write_temp("sensor.csv", csv(s, "t_ms,u,enc,i_mA", 1e3, true, 1e3));
  const std::string cfg = write_temp("sensor.yaml", "data:\n  files: [" + rec + "]\n"
                                     "  columns: {time: t_ms, voltage: u, position: enc, current: i_mA}\n"
                                     "  units: {time: ms, position: counts, current: mA}\n"
                                     "  counts_per_rev: 2000\n");
  const json j = run_json("fit " + cfg);
  ASSERT_TRUE(j.contains("warnings"));
  const std::string w = all_warnings(j);
  EXPECT_NE(w.find("current: 1 outlier(s)"), std::string::npos) << w;
  EXPECT_NE(w.find("0.9 s (line 902)"), std::string::npos) << w;
  EXPECT_TRUE(j["solver"]["robust_refit"].get<bool>());
  // Encoder counts repeat at the rests: the covariance counts each run of equal samples as one.
  EXPECT_EQ(j["solver"]["covariance_estimator"], "run-robust");
  ASSERT_EQ(j["outliers"].size(), 1u);
  EXPECT_EQ(j["outliers"][0]["lines"][0].get<int>(), 902);
  EXPECT_NEAR(j["noise"]["position"]["lattice_step"].get<double>(), 2 * M_PI / kCounts, 1e-9);
  EXPECT_NEAR(j["noise"]["current"]["lattice_step"].get<double>(), kAdcStep_mA * 1e-3, 1e-9);
  for (const char* ch : {"position", "current"}) {
    const std::string src = j["noise"][ch]["source"].get<std::string>();
    EXPECT_TRUE(src == "residual" || src == "quantization floor") << ch << ": " << src;
  }
  for (int i = 0; i < 5; ++i) {
    const auto& p = j["parameters"][kNames[i]];
    ASSERT_TRUE(p["identifiable"].get<bool>()) << kNames[i];
    const double v = p["value"].get<double>(), sd = p["std"].get<double>();
    EXPECT_LE(std::abs(v - kTruth[i]), std::max(3 * sd, 0.01 * kTruth[i])) << kNames[i] << " = " << v << " +- " << sd;
  }
  const double chi2 = j["solver"]["reduced_chi2"].get<double>();
  EXPECT_GT(chi2, 0.7);
  EXPECT_LT(chi2, 1.4);
}

TEST(CliFitSensors, FitRecordCsvWhereAConfigStands) {
  Samples s = sensor_samples();
  s.adc[900] -= 400;  // no glitch: nothing to warn about
  const std::string rec = write_temp("clean.csv", csv(s, "time_s,voltage_V,position_rad,current_A", 1.0, false, 1.0));
  const json a = run_json("fit " + rec);
  const json b = run_json("fit --data " + rec);
  for (const char* n : kNames)
    EXPECT_DOUBLE_EQ(a["parameters"][n]["value"].get<double>(), b["parameters"][n]["value"].get<double>()) << n;
  ASSERT_TRUE(a["warnings"].is_array());
  EXPECT_TRUE(a["warnings"].empty()) << all_warnings(a);
  EXPECT_EQ(a["data"][0].get<std::string>(), rec);
  // The table prints the same result; a YAML config still goes the config way.
  const RunResult t = run_jointdyn("fit " + rec + " -q");
  EXPECT_EQ(t.exit_code, 0) << t.err;
  EXPECT_NE(t.out.find("jointdyn fit: " + rec), std::string::npos) << t.out;
}

TEST(CliFitSensors, TimeInMsDeclaredAsSecondsIsDoubted) {
  const Samples s = sensor_samples();
  const std::string rec = write_temp("ms_as_s.csv", csv(s, "time_s,voltage_V,position_rad,current_A", 1e3, false, 1.0));
  RunResult raw;
  const json j = run_json("fit " + rec, &raw);
  EXPECT_EQ(raw.exit_code, 0);
  const std::string w = all_warnings(j);
  EXPECT_NE(w.find("the time column is in ms"), std::string::npos) << w;
  EXPECT_NE(w.find("L/R = "), std::string::npos) << w;
  // The table says it before the results.
  const RunResult t = run_jointdyn("fit " + rec + " -q");
  EXPECT_EQ(t.exit_code, 0);
  const auto wpos = t.out.find("warning: "), ppos = t.out.find("parameter ");
  EXPECT_TRUE(wpos != std::string::npos && wpos < ppos) << t.out;
}

TEST(CliFitSensors, CurrentInMaDeclaredAsAmperesIsDoubted) {
  const Samples s = sensor_samples();
  const std::string rec = write_temp("mA_as_A.csv", csv(s, "time_s,voltage_V,position_rad,current_A", 1.0, false, 1e3));
  RunResult raw;
  const json j = run_json("fit " + rec, &raw);
  EXPECT_EQ(raw.exit_code, 0);
  const std::string w = all_warnings(j);
  EXPECT_NE(w.find("is the current in mA?"), std::string::npos) << w;
  EXPECT_NE(w.find("R = "), std::string::npos) << w;
}

}  // namespace
}  // namespace jointdyn::test
