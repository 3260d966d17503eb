// tests/cli_design_robust_test.cpp: issue 13 items 3-6 end to end: --range certificates, the arm
// over its workspace, the gear ratio from a fit (with and without Jm), the refusal on a fit that
// did not determine its parameters (margins still work), and what the optimum is made of.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "cli_util.hpp"

namespace jointdyn::test {
namespace {
using Json = nlohmann::json;

Json parse(const RunResult& r) {
  try {
    return Json::parse(r.out);
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not JSON: " << e.what() << "\nstdout:\n" << r.out << "\nstderr:\n" << r.err;
    return Json::object();
  }
}

TEST(CliDesignRobust, RangeOfJGivesACertificateWithItsDenseCheck) {
  const auto r = run_jointdyn("design configs/paper_joint1.yaml --range J=0.0005:0.02 --check-points 1000 --format json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json j = parse(r)["joints"][0];
  const Json& rb = j["robust"];
  EXPECT_TRUE(rb["certified"].get<bool>());
  EXPECT_EQ(rb["certificate"]["check_points"], 1000);
  ASSERT_GE(rb["certificate"]["constraints"].size(), 3u);
  for (const auto& c : rb["certificate"]["constraints"]) {
    EXPECT_TRUE(c["satisfied"].get<bool>()) << c["name"];
    EXPECT_EQ(c["check_violations"], 0) << c["name"];
    if (c["sense"] == ">=") {
      EXPECT_GE(c["worst_value"].get<double>(), c["bound"].get<double>() - 1e-9) << c["name"];
      // The refined search finds a point at least as bad as the 1000 random ones.
      EXPECT_LE(c["worst_value"].get<double>(), c["check_worst_value"].get<double>() + 1e-9) << c["name"];
    }
    const double J = c["worst_point"]["J"].get<double>();
    EXPECT_GE(J, 0.0005);
    EXPECT_LE(J, 0.02);
  }
  // The nominal optimum (the config's J = 0.001) falls short somewhere in the range.
  bool fails = false;
  for (const auto& c : rb["nominal"]["certificate"]["constraints"]) fails = fails || !c["satisfied"].get<bool>();
  EXPECT_TRUE(fails);
}

TEST(CliDesignRobust, ArmWorkspaceTextNamesWhereEachWorstCaseIs) {
  const auto r = run_jointdyn("design configs/design_arm.yaml --robust workspace --joint shoulder");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("certificate"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("at q = (shoulder"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("certified: every constraint holds"), std::string::npos) << r.out;
}

TEST(CliDesignRobust, BadRobustValuesExitTwo) {
  auto r = run_jointdyn("design configs/paper_joint1.yaml --robust workspace");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("needs an arm config"), std::string::npos) << r.err;
  r = run_jointdyn("design configs/paper_joint1.yaml --range J=0.004:0.001");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--range J=0.004:0.001"), std::string::npos) << r.err;
  r = run_jointdyn("design configs/paper_joint1.yaml --range B=0.001:0.01");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("is a design variable"), std::string::npos) << r.err;
  r = run_jointdyn("design configs/paper_joint1.yaml --robust fit:0");
  EXPECT_EQ(r.exit_code, 2);
  // paper_joint1.yaml gives the total J: a range or a variable of its components changes nothing.
  r = run_jointdyn("design configs/paper_joint1.yaml --range Jl=0.001:0.01");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("would change nothing"), std::string::npos) << r.err;
  r = run_jointdyn("design configs/paper_joint1.yaml --vary Jm=1e-4:1e-2");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("would change nothing"), std::string::npos) << r.err;
  r = run_jointdyn("design configs/puma560.yaml --joint joint2 --range Jl=0.1:0.2 --robust workspace");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("give one of them"), std::string::npos) << r.err;
  r = run_jointdyn("design configs/paper_joint1.yaml --robust fit:2");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("needs a fitted model"), std::string::npos) << r.err;
}

TEST(CliDesignRobust, OptimumSaysWhatItIsMadeOf) {
  const auto t = run_jointdyn("design configs/paper_joint1.yaml");
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_EQ(t.out.find("bound dB"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("(GM >= 6 dB, PM >= 45 deg, closed loop stable)"), std::string::npos) << t.out;
  const auto r = run_jointdyn("design configs/paper_joint1.yaml --format json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json j = parse(r)["joints"][0];
  // Joint I, classic: PM = 45 deg holds B inside its box (README: B = 1.369e-3).
  EXPECT_FALSE(j["variables"][0]["at_bound"].get<bool>());
  ASSERT_EQ(j["active_constraints"].size(), 1u);
  EXPECT_EQ(j["active_constraints"][0], "pm_min_deg");
  // The arm's shoulder: peak:paper rises as B falls (Kv = Kt / (B R + n Ke Kt)) and the gear ratio
  // meets PM = 45 deg, so nothing stops B: it ends on its lower bound 1e-5.
  const auto sh = run_jointdyn("design configs/design_arm.yaml --joint shoulder --format json");
  ASSERT_EQ(sh.exit_code, 0) << sh.err;
  const Json js = parse(sh)["joints"][0];
  ASSERT_EQ(js["variables"][0]["name"], "B");
  EXPECT_TRUE(js["variables"][0]["at_bound"].get<bool>());
  EXPECT_EQ(js["variables"][0]["bound_side"], "lower");
  EXPECT_NEAR(js["design"]["B"].get<double>(), 1e-5, 1e-14);
  const auto st = run_jointdyn("design configs/design_arm.yaml --joint shoulder");
  EXPECT_NE(st.out.find("is at its lower bound"), std::string::npos) << st.out;
  // The arm: components known, so the inertia-matching ratio sqrt(Jl/Jm) is printed beside n.
  const auto a = run_jointdyn("design configs/design_arm.yaml --joint elbow --format json");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const Json e = parse(a)["joints"][0];
  // Elbow: Jl = m L^2 / 3 = 0.06 * 0.81 / 3 = 0.0162 kg m^2, Jm = 0.0003: sqrt(54).
  EXPECT_NEAR(e["inertia_matching_n"].get<double>(), std::sqrt(0.0162 / 0.0003), 1e-9);
  const auto at = run_jointdyn("design configs/design_arm.yaml --joint elbow");
  EXPECT_NE(at.out.find("inertia matching sqrt(Jl/Jm) = 7.34847"), std::string::npos) << at.out;
  EXPECT_NE(at.out.find("  active      "), std::string::npos) << at.out;
}

// A fit of the paper's joint I (n = 1, J = 0.001 total) from its step data, for the gear tests.
std::string joint1_fit() {
  static const std::string path = [] {
    const std::string p = temp_dir() + "/fit.yaml";
    const auto r = run_jointdyn("fit --data datasets/paper_joint1_step.csv --out " + p);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return p;
  }();
  return path;
}

TEST(CliDesignRobust, GearRatioOnAFitNeedsTheMotorInertia) {
  const std::string fit = joint1_fit();
  auto r = run_jointdyn("design --model " + fit + " --vary n=1:50");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.err.find("needs the motor inertia Jm"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--set Jm="), std::string::npos) << r.err;
  r = run_jointdyn("design --model " + fit + " --set Jm=0.0002");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no effect unless the gear ratio is varied"), std::string::npos) << r.err;
  r = run_jointdyn("design --model " + fit + " --set Jm=0.01 --vary n=1:50");  // n Jm above the fitted J
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("is not below the fitted J"), std::string::npos) << r.err;
}

TEST(CliDesignRobust, GearRatioOnAFitWithJmMatchesTheSameJointGivenByComponents) {
  const std::string fit = joint1_fit();
  // B named beside n in both runs: only the named variables are free.
  const auto r = run_jointdyn("design --model " + fit + " --set Jm=0.0002 --vary B=1e-5:10 --vary n=1:50 --format json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json j = parse(r);
  const Json& g = j["gear_from_fit"];
  const double J = g["J_fit"].get<double>(), n0 = g["n_fit"].get<double>();
  EXPECT_NEAR(J, 0.001, 0.02 * 0.001);  // the truth of paper_joint1_step.csv
  EXPECT_NEAR(g["Jl"].get<double>(), n0 * (J - n0 * 0.0002), 1e-15);
  // The same joint by components (Jm = 0.0002, Jl = 0.0008, B the total 0.001) designs to the same n.
  const std::string cfg = write_temp("components.yaml",
                                     "joint:\n  motor_inertia_kg_m2: 0.0002\n  link_inertia_kg_m2: 0.0008\n"
                                     "  damping_Nms_per_rad: 0.001\n  resistance_ohm: 2.5\n  inductance_H: 0.004\n"
                                     "  torque_constant_Nm_per_A: 0.1\n  back_emf_V_s_per_rad: 0.1\n  gear_ratio: 1\n");
  const auto c = run_jointdyn("design " + cfg + " --vary B=1e-5:10 --vary n=1:50 --format json");
  ASSERT_EQ(c.exit_code, 0) << c.err;
  const double n_fit = j["joints"][0]["design"]["n"].get<double>();
  const double n_truth = parse(c)["joints"][0]["design"]["n"].get<double>();
  EXPECT_NEAR(n_fit, n_truth, 0.03 * n_truth);
  EXPECT_GT(std::abs(n_truth - 1.0), 0.1);  // the gear ratio matters here
  const auto t = run_jointdyn("design --model " + fit + " --set Jm=0.0002 --vary n=1:50");
  EXPECT_NE(t.out.find("Jl = n (J - n Jm) = "), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("B kept as the fitted link-side total"), std::string::npos) << t.out;  // B not named: fixed
}

TEST(CliDesignRobust, UndeterminedFitIsRefusedByDesignButNotByMargins) {
  const std::string p = temp_dir() + "/pos.yaml";
  const auto f = run_jointdyn("fit --data datasets/heavy_position_only_prbs.csv --format json --out " + p);
  ASSERT_EQ(f.exit_code, 0) << f.err;
  const Json fj = parse(f);
  ASSERT_FALSE(fj["undetermined"].empty());
  const auto d = run_jointdyn("design --model " + p);
  EXPECT_EQ(d.exit_code, 2) << d.out;
  EXPECT_NE(d.err.find("could not determine"), std::string::npos) << d.err;
  for (const auto& u : fj["undetermined"]) {
    if (u == "B") continue;  // the design varies B itself
    EXPECT_NE(d.err.find(u.get<std::string>()), std::string::npos) << u << "\n" << d.err;
  }
  const auto m = run_jointdyn("margins " + p + " --format json");
  EXPECT_EQ(m.exit_code, 0) << m.err;
}

}  // namespace
}  // namespace jointdyn::test
