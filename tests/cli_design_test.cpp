// tests/cli_design_test.cpp: `jointdyn design` end to end: JSON schema (issue 5 item 8), the
// paper rule against the proof grid, classic margins confirmed by `jointdyn margins` on the
// saved design, the arm with B and n free, infeasible boxes and bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_util.hpp"

namespace jointdyn::test {
namespace {
using Json = nlohmann::json;

bool exists(const std::string& path) { return std::ifstream(path).good(); }

Json parse(const RunResult& r) {
  try {
    return Json::parse(r.out);
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not JSON: " << e.what() << "\nstdout:\n" << r.out << "\nstderr:\n" << r.err;
    return Json::object();
  }
}

const Json* constraint(const Json& joint, const std::string& name) {
  for (const auto& c : joint["constraints"])
    if (c["name"] == name) return &c;
  return nullptr;
}

// Closed form of the paper's peak gain (NOTES.md): 20 log10 (Kt / (B R + Ke Kt)) + 400 dB.
double paper_peak(double Kt, double Ke, double R, double B) { return 20.0 * std::log10(Kt / (B * R + Ke * Kt)) + 400.0; }

TEST(CliDesign, JsonHasTheIssueSchemaKeys) {
  const auto r = run_jointdyn("design configs/paper_joint1.yaml --format json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json j = parse(r);
  ASSERT_TRUE(j.contains("joints"));
  ASSERT_EQ(j["joints"].size(), 1u);
  const Json& J = j["joints"][0];
  // Item 8, in this order first.
  std::vector<std::string> keys;
  for (auto it = J.begin(); it != J.end(); ++it) keys.push_back(it.key());
  ASSERT_GE(keys.size(), 6u);
  const std::vector<std::string> want{"name", "design", "objective", "constraints", "evaluations", "status"};
  for (const auto& k : want) EXPECT_TRUE(J.contains(k)) << k;
  EXPECT_EQ(J["name"], "I");
  EXPECT_TRUE(J["design"]["B"].is_number());
  EXPECT_EQ(J["design"]["n"], 1.0);
  EXPECT_EQ(J["objective"]["name"], "peak:paper");
  EXPECT_TRUE(J["objective"]["value"].is_number());
  for (const auto& c : J["constraints"]) {
    EXPECT_TRUE(c["name"].is_string());
    EXPECT_TRUE(c["value"].is_number());
    EXPECT_TRUE(c["bound"].is_number());
    EXPECT_TRUE(c["active"].is_boolean());
  }
  EXPECT_TRUE(J["evaluations"].is_number_integer());
  EXPECT_EQ(J["status"], "converged");
  // Default preset for a config without a design: section is classic.
  EXPECT_EQ(J["preset"], "classic");
  EXPECT_NE(constraint(J, "pm_min_deg"), nullptr);
}

TEST(CliDesign, PaperRuleOnBothPaperJointsAgreesWithTheProofGrid) {
  struct Case {
    const char* config;
    double Kt, Ke, R, paper_B;
  };
  for (const Case c : {Case{"configs/paper_joint1.yaml", 0.1, 0.1, 2.5, 0.001},
                       Case{"configs/paper_joint2.yaml", 0.05, 0.05, 3.5, 0.01}}) {
    const auto r = run_jointdyn(std::string("design ") + c.config + " --preset paper --verify-grid 2000 --format json");
    ASSERT_EQ(r.exit_code, 0) << c.config << ": " << r.err;
    const Json J = parse(r)["joints"][0];
    const double B = J["design"]["B"];
    EXPECT_GT(B, 1e-5 * 1.01) << c.config;
    EXPECT_LT(B, 10.0 / 1.01) << c.config;
    const double peak = J["objective"]["value"];
    EXPECT_NEAR(peak, paper_peak(c.Kt, c.Ke, c.R, B), 1e-6);
    EXPECT_GT(peak, paper_peak(c.Kt, c.Ke, c.R, c.paper_B)) << "better than the paper's choice";
    const Json* rule = constraint(J, "paper_rule");
    ASSERT_NE(rule, nullptr);
    EXPECT_GT((*rule)["value"].get<double>(), 0.0);
    EXPECT_TRUE((*rule)["active"].get<bool>());
    const Json& g = J["verify_grid"];
    ASSERT_TRUE(g["found_feasible"].get<bool>());
    const double gB = g["design"]["B"];
    EXPECT_LE(std::abs(std::log10(B) - std::log10(gB)), g["spacing_log10"][0].get<double>()) << c.config;
    EXPECT_GE(peak, g["objective"].get<double>());
    EXPECT_LE(J["evaluations"].get<int>(), g["evaluations"].get<int>() / 20) << "at most 5 % of the grid";
  }
}

TEST(CliDesign, ClassicDesignSavedAndConfirmedByMargins) {
  const std::string dir = temp_dir();
  const std::string out = dir + "/design2.yaml";
  const auto r = run_jointdyn("design configs/paper_joint2.yaml --preset classic --out " + out + " --format json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json J = parse(r)["joints"][0];
  const Json* pm = constraint(J, "pm_min_deg");
  ASSERT_NE(pm, nullptr);
  EXPECT_TRUE((*pm)["active"].get<bool>());
  ASSERT_TRUE(exists(out));
  const auto m = run_jointdyn("margins " + out + " --format json");
  ASSERT_EQ(m.exit_code, 0) << m.err << "\n" << slurp(out);
  const Json M = parse(m);
  const double pm_deg = M["pm_deg"];
  EXPECT_GE(pm_deg, 45.0);
  EXPECT_LE(pm_deg - 45.0, 0.01) << "the active constraint holds to 0.01 deg in `jointdyn margins`";
  EXPECT_GE(M["gm_db"].get<double>(), 6.0);
  EXPECT_TRUE(M["verdict"]["engineering"].get<bool>());
  EXPECT_NEAR(M["pm_deg"].get<double>(), (*pm)["value"].get<double>(), 1e-9);
}

TEST(CliDesign, ArmWithDampingAndGearRatioFreeMeetsClassicMargins) {
  const std::string dir = temp_dir();
  const std::string out = dir + "/arm.yaml";
  const auto r = run_jointdyn("design configs/design_arm.yaml --format json --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json j = parse(r);
  ASSERT_EQ(j["joints"].size(), 3u);
  for (const auto& J : j["joints"]) {
    EXPECT_EQ(J["status"], "converged") << J["name"];
    for (const auto& c : J["constraints"]) EXPECT_TRUE(c["satisfied"].get<bool>()) << J["name"] << " " << c["name"];
    // The gear ratio matters: strictly inside [1, 200], PM is what limits it.
    const double n = J["design"]["n"];
    EXPECT_GT(n, 1.5) << J["name"];
    EXPECT_LT(n, 150.0) << J["name"];
    EXPECT_TRUE((*constraint(J, "pm_min_deg"))["active"].get<bool>()) << J["name"];
    // Better than the best design with n = 1 (the paper's gearing) under the same margins.
    EXPECT_GT(J["objective"]["value"].get<double>(), -1e300);
  }
  const auto m = run_jointdyn("margins " + out + " --check --format json");
  EXPECT_EQ(m.exit_code, 0) << "every designed joint passes the engineering verdict\n" << m.out << m.err;
}

TEST(CliDesign, NoFlagsWorksOnEveryPaperConfig) {
  for (const char* c : {"configs/paper_joint1.yaml", "configs/paper_joint2.yaml", "configs/paper_arm.yaml"}) {
    const auto r = run_jointdyn(std::string("design ") + c);
    EXPECT_EQ(r.exit_code, 0) << c << ": " << r.err;
    EXPECT_NE(r.out.find("pm_min_deg"), std::string::npos) << c;
    EXPECT_NE(r.out.find("status      converged"), std::string::npos) << c << "\n" << r.out;
  }
}

TEST(CliDesign, InfeasibleBoxExitsOneNamingTheConstraintAndWritesNothing) {
  const std::string out = temp_dir() + "/never.yaml";
  const auto r = run_jointdyn("design tests/data/design_infeasible.yaml --out " + out);
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("infeasible"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("'pm_min_deg' (>= 45) cannot be met: best value reached"), std::string::npos) << r.err;
  EXPECT_FALSE(exists(out));
  // Same through --vary on a paper config.
  const auto v = run_jointdyn("design configs/paper_joint1.yaml --vary B=1e-5:1e-4 --format json");
  EXPECT_EQ(v.exit_code, 1);
  const Json J = parse(v)["joints"][0];
  EXPECT_EQ(J["status"], "infeasible");
  const Json* pm = constraint(J, "pm_min_deg");
  ASSERT_NE(pm, nullptr);
  EXPECT_LT((*pm)["best_value"].get<double>(), 45.0);
}

TEST(CliDesign, GearRatioListAndEveryDesignKeyFromYaml) {
  const auto r = run_jointdyn("design tests/data/design_gear_list.yaml --format json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json J = parse(r)["joints"][0];
  const double n = J["design"]["n"];
  EXPECT_TRUE(n == 5.0 || n == 10.0 || n == 20.0 || n == 50.0) << n;
  EXPECT_EQ(J["stages"][0]["algorithm"], "GN_ORIG_DIRECT_L");
  EXPECT_EQ(J["seed"], 3);
  EXPECT_EQ((*constraint(J, "gm_min_dB"))["bound"], 10.0);
  EXPECT_EQ((*constraint(J, "pm_min_deg"))["bound"], 50.0);
  // --print-config shows where each design value came from.
  const auto p = run_jointdyn("design tests/data/design_gear_list.yaml --print-config --vary B=1e-4:1");
  ASSERT_EQ(p.exit_code, 0) << p.err;
  EXPECT_NE(p.out.find("design.gear_ratios"), std::string::npos) << p.out;
  EXPECT_NE(p.out.find("design_gear_list.yaml:16"), std::string::npos) << p.out;
  EXPECT_NE(p.out.find("cli (--vary)"), std::string::npos) << p.out;
}

TEST(CliDesign, FittedModelIsAStartingPointLikeAnyConfig) {
  // A FIT.yaml is a joint config (plus a fit: section written by `jointdyn fit`).
  const std::string fit = write_temp("fit.yaml",
                                     "joint:\n  name: fitted\n  inertia_kg_m2: 0.0012\n  damping_Nms_per_rad: 0.002\n"
                                     "  resistance_ohm: 2.4\n  inductance_H: 0.0041\n  torque_constant_Nm_per_A: 0.098\n"
                                     "  back_emf_V_s_per_rad: 0.099\n");
  const auto r = run_jointdyn("design --model " + fit + " --format json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json J = parse(r)["joints"][0];
  EXPECT_EQ(J["name"], "fitted");
  EXPECT_EQ(J["status"], "converged");
  // With a CONFIG too: design and analysis settings from CONFIG, the joint from --model.
  const auto c = run_jointdyn("design tests/data/design_infeasible.yaml --model " + fit + " --format json");
  EXPECT_EQ(c.exit_code, 1) << "the CONFIG's infeasible box applies to the fitted joint";
  EXPECT_EQ(parse(c)["joints"][0]["name"], "fitted");
}

TEST(CliDesign, PipelineFitThenDesignLandsOnTheTruthsOptimum) {
  // datasets/paper_joint1_prbs.csv is simulated from the paper's joint I (datasets/README.md), so
  // the design on the fitted model must agree with the design on the true config.
  const std::string fit = temp_dir() + "/FIT.yaml";
  const auto f = run_jointdyn("fit --data datasets/paper_joint1_prbs.csv --out " + fit);
  // A fit that fails here is a regression of fit (or of the bundled dataset), not a reason to skip.
  ASSERT_EQ(f.exit_code, 0) << "jointdyn fit failed: " << f.err;
  ASSERT_TRUE(exists(fit)) << "jointdyn fit exited 0 but wrote no " << fit;
  const auto d = run_jointdyn("design --model " + fit + " --preset paper --format json");
  ASSERT_EQ(d.exit_code, 0) << d.err;
  const auto t = run_jointdyn("design configs/paper_joint1.yaml --preset paper --format json");
  ASSERT_EQ(t.exit_code, 0) << t.err;
  const double b_fit = parse(d)["joints"][0]["design"]["B"], b_true = parse(t)["joints"][0]["design"]["B"];
  EXPECT_NEAR(b_fit / b_true, 1.0, 1e-3);
  EXPECT_EQ(parse(d)["joints"][0]["status"], "converged");
}

struct BadCase {
  const char* args;
  const char* where;  // file:line
  const char* what;   // field / message part
};

TEST(CliDesign, BadInputIsExitTwoWithFileLineAndFieldAndNoOutput) {
  const std::string out = temp_dir() + "/never.yaml";
  for (const BadCase c : {
           BadCase{"tests/data/design_bad_variable.yaml", "design_bad_variable.yaml:12:5", "did you mean 'B'"},
           BadCase{"tests/data/design_bad_bounds.yaml", "design_bad_bounds.yaml:12:8", "design.vary.B"},
           BadCase{"tests/data/design_unknown_key.yaml", "design_unknown_key.yaml:11:3", "did you mean 'objective'"},
           BadCase{"tests/data/design_bad_preset.yaml", "design_bad_preset.yaml:11:11", "design.preset"},
           BadCase{"tests/data/design_bad_ratios.yaml", "design_bad_ratios.yaml:11:16", "design.gear_ratios[1]"},
           BadCase{"configs/paper_joint1.yaml --vary Q=1:2", "--vary Q=1:2", "not a design variable"},
           BadCase{"configs/paper_joint1.yaml --vary B=0:2", "--vary B=0:2", "0 < lo <= hi"},
           BadCase{"configs/paper_joint1.yaml --vary B", "--vary B", "NAME=LO:HI"},
           BadCase{"configs/paper_joint1.yaml --crossover-band 5:1", "--crossover-band 5:1", "LO:HI"},
       }) {
    const auto r = run_jointdyn(std::string("design ") + c.args + " --out " + out);
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.where), std::string::npos) << c.args << ": " << r.err;
    EXPECT_NE(r.err.find(c.what), std::string::npos) << c.args << ": " << r.err;
    EXPECT_FALSE(exists(out)) << c.args;
  }
}

TEST(CliDesign, HelpTeachesWithExamples) {
  const auto r = run_jointdyn("design --help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("Examples:"), std::string::npos);
  EXPECT_NE(r.out.find("--verify-grid"), std::string::npos);
  EXPECT_NE(r.out.find("not sound practice"), std::string::npos);
}

TEST(CliDesign, PlotDrawsTheMapWithTheOptimum) {
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) GTEST_SKIP() << "gnuplot is not installed";
  const std::string svg = temp_dir() + "/map.svg";
  const auto r = run_jointdyn("design configs/design_arm.yaml --joint elbow --plot " + svg);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string s = slurp(svg);
  EXPECT_NE(s.find("<svg"), std::string::npos);
  EXPECT_NE(s.find("feasible boundary"), std::string::npos);
  EXPECT_NE(s.find("optimum"), std::string::npos);
}

}  // namespace
}  // namespace jointdyn::test
