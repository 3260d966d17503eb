// tests/cli_fit_datasets_test.cpp: `jointdyn fit` end to end on every dataset in datasets/,
// from no config and from starts off by a factor 3, checked against the truth files.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>

#include "cli_util.hpp"

namespace jointdyn::test {
namespace {

using nlohmann::json;

std::map<std::string, double> read_truth(const std::string& csv) {
  const std::string path = source_dir() + "/" + csv.substr(0, csv.size() - 4) + ".truth.yaml";
  std::ifstream in(path);
  std::map<std::string, double> t;
  std::string line;
  const std::regex re(R"(^\s+(\w+):\s+([-0-9.eE+]+)\s*$)");
  std::smatch m;
  while (std::getline(in, line))
    if (std::regex_match(line, m, re)) t[m[1]] = std::stod(m[2]);
  return t;
}

const std::vector<std::pair<std::string, std::string>> kParams = {{"J", "inertia_kg_m2"},
                                                                  {"B", "damping_Nms_per_rad"},
                                                                  {"R", "resistance_ohm"},
                                                                  {"L", "inductance_H"},
                                                                  {"Kt", "torque_constant_Nm_per_A"}};

json fit_json(const std::string& args) {
  const RunResult r = run_jointdyn("fit " + args + " --format json -q");
  EXPECT_EQ(r.exit_code, 0) << args << "\n" << r.err;
  try {
    return json::parse(r.out);
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not JSON: " << e.what() << "\n" << r.out.substr(0, 500);
    return json::object();
  }
}

void expect_truth(const json& j, const std::map<std::string, double>& truth, const std::string& what) {
  for (const auto& [name, key] : kParams) {
    ASSERT_TRUE(truth.count(key)) << what << ": truth has no " << key;
    const auto& p = j["parameters"][name];
    ASSERT_TRUE(p["identifiable"].get<bool>()) << what << ": " << name << " not identifiable";
    const double v = p["value"].get<double>(), s = p["std"].get<double>(), t = truth.at(key);
    const double err = std::abs(v - t);
    EXPECT_TRUE(err <= 0.01 * t || err <= 3 * s)
        << what << ": " << name << " = " << v << " +- " << s << ", truth " << t << " (" << 100 * err / t << " %)";
  }
}

const std::vector<std::string> kRecords = {
    "datasets/paper_joint1_step.csv", "datasets/paper_joint1_prbs.csv", "datasets/paper_joint1_chirp.csv",
    "datasets/paper_joint2_step.csv", "datasets/paper_joint2_prbs.csv", "datasets/paper_joint2_chirp.csv",
    "datasets/servo_step.csv",        "datasets/servo_prbs.csv",        "datasets/servo_chirp.csv",
    "datasets/heavy_step.csv",        "datasets/heavy_prbs.csv",        "datasets/heavy_chirp.csv"};

class DatasetFit : public ::testing::TestWithParam<std::string> {};

TEST_P(DatasetFit, FromNoConfigWithinOnePercentOrThreeSigma) {
  const std::string f = GetParam();
  const json j = fit_json("--data " + f);
  ASSERT_TRUE(j.contains("parameters"));
  expect_truth(j, read_truth(f), f);
  EXPECT_TRUE(j["identifiable"].get<bool>());
  EXPECT_GT(j["fit_percent"]["position"].get<double>(), 95.0);
  EXPECT_GT(j["fit_percent"]["current"].get<double>(), 95.0);
  EXPECT_EQ(j["solver"]["termination"], "CONVERGENCE");
}

TEST_P(DatasetFit, FromStartsOffByFactorThreeEitherWay) {
  const std::string f = GetParam();
  const auto truth = read_truth(f);
  for (int pattern = 0; pattern < 2; ++pattern) {
    std::string args = "--data " + f;
    int k = 0;
    for (const auto& [name, key] : kParams) {
      const bool up = (k++ % 2 == 0) == (pattern == 0);
      char buf[64];
      std::snprintf(buf, sizeof buf, " --initial %s=%.9g", name.c_str(), truth.at(key) * (up ? 3.0 : 1.0 / 3.0));
      args += buf;
    }
    const json j = fit_json(args);
    ASSERT_TRUE(j.contains("parameters"));
    expect_truth(j, truth, f + " pattern " + std::to_string(pattern));
  }
}

INSTANTIATE_TEST_SUITE_P(Datasets, DatasetFit, ::testing::ValuesIn(kRecords), [](const auto& info) {
  std::string n = info.param.substr(9, info.param.size() - 13);
  for (char& c : n)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return n;
});

TEST(CliFit, JointFitOfTwoRecordsSharesParameters) {
  const json j = fit_json("--data datasets/paper_joint1_prbs.csv --data datasets/paper_joint1_chirp.csv");
  expect_truth(j, read_truth("datasets/paper_joint1_prbs.csv"), "two records");
  EXPECT_EQ(j["records"].size(), 2u);
  EXPECT_EQ(j["data"].size(), 2u);
}

// --plot draws every record's channels (trace and residual panels), not only the first record's.
TEST(CliFit, PlotDrawsEveryRecord) {
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) GTEST_SKIP() << "gnuplot is not installed";
  const std::string svg = temp_dir() + "/fit2.svg";
  const auto r = run_jointdyn("fit --data datasets/paper_joint1_step.csv --data datasets/paper_joint1_prbs.csv --quiet --plot " + svg);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string s = slurp(svg);
  EXPECT_NE(s.find("<svg"), std::string::npos);
  EXPECT_NE(s.find("measured and fitted (datasets/paper_joint1_step.csv)"), std::string::npos);
  EXPECT_NE(s.find("measured and fitted (datasets/paper_joint1_prbs.csv)"), std::string::npos);
  EXPECT_NE(s.find("residual [A]"), std::string::npos);
}

TEST(CliFit, PositionOnlyAllFreeIsNotIdentifiableAndSaysWhy) {
  const json j = fit_json("--data datasets/heavy_position_only_prbs.csv");
  EXPECT_FALSE(j["identifiable"].get<bool>());
  for (const char* p : {"J", "B", "R", "L", "Kt"}) {
    EXPECT_FALSE(j["parameters"][p]["identifiable"].get<bool>()) << p;
    EXPECT_TRUE(j["parameters"][p]["value"].is_null()) << p << " printed as a number";
  }
  const std::string advice = j["advice"];
  EXPECT_NE(advice.find("current"), std::string::npos) << advice;
  // b0 = Kt/(J L) = 0.5/(0.05*0.01) = 1000, a1 = R/L + B/J = 130, a0 = (B R + Kt^2)/(J L) = 1700
  const std::map<std::string, double> want{{"b0", 1000.0}, {"a1", 130.0}, {"a0", 1700.0}};
  for (const auto& [name, v] : want) {
    const auto& c = j["combinations"][name];
    EXPECT_TRUE(c["determined"].get<bool>()) << name;
    EXPECT_NEAR(c["value"].get<double>(), v, std::max(0.01 * v, 3 * c["std"].get<double>())) << name;
  }
}

TEST(CliFit, PositionOnlyWithRAndLFixedIsIdentified) {
  const json j = fit_json("--data datasets/heavy_position_only_prbs.csv --fix R=1.2 --fix L=0.01");
  EXPECT_TRUE(j["identifiable"].get<bool>()) << j["advice"];
  const std::map<std::string, double> t{{"J", 0.05}, {"B", 0.5}, {"Kt", 0.5}};
  for (const auto& [name, v] : t) {
    const double x = j["parameters"][name]["value"].get<double>();
    EXPECT_NEAR(x, v, 0.01 * v) << name;
  }
  EXPECT_TRUE(j["parameters"]["R"]["fixed"].get<bool>());
  EXPECT_EQ(j["parameters"]["R"]["value"].get<double>(), 1.2);
}

TEST(CliFit, FrequencyResponseWithRAndLFixed) {
  const json j = fit_json("--data datasets/heavy_frf.csv --fix R=1.2 --fix L=0.01");
  EXPECT_TRUE(j["identifiable"].get<bool>()) << j["advice"];
  const std::map<std::string, double> t{{"J", 0.05}, {"B", 0.5}, {"Kt", 0.5}};
  for (const auto& [name, v] : t) {
    const double x = j["parameters"][name]["value"].get<double>(), s = j["parameters"][name]["std"].get<double>();
    EXPECT_LE(std::abs(x - v), 3 * s) << name << " = " << x << " +- " << s;
  }
  EXPECT_GT(j["fit_percent"]["frf_magnitude_dB"].get<double>(), 95.0);
}

// A frequency-response file without weights: log-magnitude and phase are weighed by their own
// residual noise, which the fit reports and which must match what was simulated (0.3 dB and
// 0.1 deg here: very different shares), and the standard deviations must cover the truth.
TEST(CliFit, FrequencyResponseNoiseIsEstimatedPerChannel) {
  const std::string f = temp_dir() + "/frf_noise.csv";
  ASSERT_EQ(run_jointdyn("simulate datasets/heavy_joint.yaml --input frf --f0 0.05 --f1 200 --points 200 "
                         "--noise-db 0.3 --noise-phase 0.1 --seed 61 --out " + f).exit_code, 0);
  const json j = fit_json("--data " + f + " --fix R=1.2 --fix L=0.01");
  EXPECT_NEAR(j["noise"]["frf_magnitude_dB"]["value"].get<double>(), 0.3, 0.3 * 0.15);
  EXPECT_NEAR(j["noise"]["frf_phase_deg"]["value"].get<double>(), 0.1, 0.1 * 0.15);
  const std::map<std::string, double> t{{"J", 0.05}, {"B", 0.5}, {"Kt", 0.5}};
  for (const auto& [name, v] : t) {
    const double x = j["parameters"][name]["value"].get<double>(), s = j["parameters"][name]["std"].get<double>();
    EXPECT_LE(std::abs(x - v), 3 * s) << name << " = " << x << " +- " << s;
  }
  EXPECT_NEAR(j["solver"]["reduced_chi2"].get<double>(), 1.0, 0.2);
}

TEST(CliFit, JsonHasTheStableKeys) {
  const json j = fit_json("--data datasets/heavy_step.csv");
  for (const char* k : {"status", "message", "parameters", "combinations", "fit_percent", "rms", "noise", "identifiable",
                        "undetermined", "advice", "correlation", "records", "solver", "data", "method"})
    EXPECT_TRUE(j.contains(k)) << k;
  for (const char* p : {"J", "B", "R", "L", "Kt", "Ke"})
    for (const char* k : {"value", "std", "identifiable", "fixed", "unit"}) EXPECT_TRUE(j["parameters"][p].contains(k)) << p << "." << k;
  for (const char* k : {"iterations", "time_s", "termination", "starts"}) EXPECT_TRUE(j["solver"].contains(k)) << k;
  EXPECT_EQ(j["parameters"]["Ke"]["value"], j["parameters"]["Kt"]["value"]);  // tied by default
  EXPECT_NEAR(j["correlation"]["J"]["J"].get<double>(), 1.0, 1e-9);
}

TEST(CliFit, FitYamlIsAModelForMarginsAndSimulate) {
  const std::string dir = temp_dir();
  const RunResult r = run_jointdyn("fit --data datasets/paper_joint1_step.csv -q --out " + dir + "/FIT.yaml");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const RunResult m = run_jointdyn("margins " + dir + "/FIT.yaml --format json");
  ASSERT_EQ(m.exit_code, 0) << m.err;
  const json mj = json::parse(m.out);
  // Paper joint I: GM = a1 a2 / (a3 Kt) = 0.0125 * 0.002504 / (4e-6 * 0.1) = 78.25 (37.87 dB)
  EXPECT_NEAR(mj["gm"].get<double>(), 78.25, 0.01 * 78.25) << m.out.substr(0, 400);
  const RunResult s = run_jointdyn("simulate " + dir + "/FIT.yaml --input step --duration 0.1 --dt 1e-3 --out " + dir +
                                   "/re.csv");
  EXPECT_EQ(s.exit_code, 0) << s.err;
  const RunResult pc = run_jointdyn("fit --data datasets/heavy_step.csv --print-config --fix R=1.2");
  EXPECT_EQ(pc.exit_code, 0);
  EXPECT_NE(pc.out.find("identify.fix.R"), std::string::npos) << pc.out;
  EXPECT_NE(pc.out.find("cli (--fix)"), std::string::npos) << pc.out;
}

TEST(CliFit, RobustLossResistsOutliers) {
  // 1 % of the current samples replaced by +-1 A spikes: Huber keeps R within 1 %.
  const std::string src = slurp(source_dir() + "/datasets/heavy_prbs.csv");
  std::istringstream in(src);
  std::string line, out;
  int k = 0;
  while (std::getline(in, line)) {
    if (k > 0 && k % 97 == 0) {
      const auto c = line.find_last_of(',');
      const double v = std::stod(line.substr(c + 1)) + ((k / 97) % 2 ? 5.0 : -5.0);
      line = line.substr(0, c + 1) + std::to_string(v);
    }
    out += line + "\n";
    ++k;
  }
  const std::string path = write_temp("outliers.csv", out);
  const json plain = fit_json("--data " + path);
  const json huber = fit_json("--data " + path + " --loss huber");
  const double Rp = plain["parameters"]["R"]["value"].get<double>();
  const double Rh = huber["parameters"]["R"]["value"].get<double>();
  EXPECT_LT(std::abs(Rh - 1.2), 0.01 * 1.2) << "huber R = " << Rh;
  EXPECT_LT(std::abs(Rh - 1.2), std::abs(Rp - 1.2)) << "plain R = " << Rp;
}

}  // namespace
}  // namespace jointdyn::test
