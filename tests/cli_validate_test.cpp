// tests/cli_validate_test.cpp: the mechanical (IDIM-LS) path end to end on synthetic records
// with known truth (inverse dynamics of an analytic motion, so the force is exact), `validate`
// on a second record, and every bad-input case: exit 2, file:line and field in the message,
// no output file written.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_util.hpp"

namespace jointdyn::test {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Truth: a revolute joint driven by a current amplifier with Kt = 0.5 N m/A.
constexpr double kJ = 0.02, kB = 0.15, kFc = 0.3, kOffset = 0.05, kKt = 0.5;

// q(t) = a1 sin(w1 t) + a2 sin(w2 t + 0.4) in degrees; i = (J q'' + B q' + Fc sign(q') + offset) / Kt.
std::string synthetic_csv(double f1, double f2, int rows, bool uniform = true) {
  std::ostringstream s;
  s.precision(12);
  s << "time_s,angle_deg,current_A\n";
  for (int k = 0; k < rows; ++k) {
    double t = k * 1e-3;
    if (!uniform && k == rows / 2) t += 0.0004;
    const double w1 = 2 * kPi * f1, w2 = 2 * kPi * f2, a1 = 0.8, a2 = 0.2;
    const double q = a1 * std::sin(w1 * t) + a2 * std::sin(w2 * t + 0.4);
    const double qd = a1 * w1 * std::cos(w1 * t) + a2 * w2 * std::cos(w2 * t + 0.4);
    const double qdd = -a1 * w1 * w1 * std::sin(w1 * t) - a2 * w2 * w2 * std::sin(w2 * t + 0.4);
    const double tau = kJ * qdd + kB * qd + kFc * (qd > 0 ? 1 : qd < 0 ? -1 : 0) + kOffset;
    s << t << "," << q * 180.0 / kPi << "," << tau / kKt << "\n";
  }
  return s.str();
}

std::string experiment_yaml(const std::string& extra = "", const std::string& cutoff = "50") {
  return "# synthetic current-driven revolute joint\n"
         "experiment:\n"
         "  name: synthetic\n"
         "  input: current\n"
         "  drive_gain: 0.5\n"
         "  position_unit: deg\n"
         "  columns:\n"
         "    time: time_s\n"
         "    position: angle_deg\n"
         "    input: current_A\n"
         "  filter:\n"
         "    order: 4\n"
         "    cutoff_Hz: " + cutoff + "\n"
         "  decimation: 5\n" + extra;
}

struct Files {
  std::string dir, config, train, test;
};
Files make_files(const std::string& yaml) {
  Files f;
  f.dir = temp_dir();
  f.config = f.dir + "/exp.yaml";
  f.train = f.dir + "/train.csv";
  f.test = f.dir + "/test.csv";
  std::ofstream(f.config) << yaml;
  std::ofstream(f.train) << synthetic_csv(0.4, 1.3, 10000);
  std::ofstream(f.test) << synthetic_csv(0.7, 2.1, 8000);
  return f;
}

bool exists(const std::string& p) { return std::ifstream(p).good(); }

TEST(CliMechanical, FitRecoversTheTruthAndReportsElectricalParametersNotIdentifiable) {
  const Files f = make_files(experiment_yaml());
  const auto r = run_jointdyn("fit " + f.config + " --data " + f.train + " --format json");
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["method"], "IDIM-LS");
  EXPECT_EQ(j["input"], "current");
  EXPECT_EQ(j["joint_type"], "revolute");
  const double truth[4] = {kJ, kB, kFc, kOffset};
  const char* names[4] = {"J", "B", "Fc", "offset"};
  for (int i = 0; i < 4; ++i) {
    const auto& p = j["parameters"][names[i]];
    EXPECT_NEAR(p["value"].get<double>(), truth[i], 0.01 * truth[i]) << names[i];
    EXPECT_GT(p["std"].get<double>(), 0.0) << names[i];
  }
  EXPECT_EQ(j["parameters"]["J"]["unit"], "kg m^2");
  EXPECT_EQ(j["parameters"]["B"]["unit"], "N m s/rad");
  for (const char* p : {"R", "L", "Ke", "Kt"}) EXPECT_TRUE(j["not_identifiable"].contains(p)) << p;
  EXPECT_FALSE(j["parameters"].contains("R"));
  EXPECT_LT(j["relative_error_pct"].get<double>(), 1.0);
  EXPECT_GT(j["condition_number"].get<double>(), 1.0);
}

TEST(CliMechanical, FitOutThenValidateOnAnotherRecord) {
  const Files f = make_files(experiment_yaml());
  const std::string fit = f.dir + "/fit.yaml";
  const auto r = run_jointdyn("fit " + f.config + " --data " + f.train + " --out " + fit);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("not identifiable: R, L, Ke"), std::string::npos) << r.out;
  ASSERT_TRUE(exists(fit));
  const auto v = run_jointdyn("validate " + fit + " --data " + f.test + " --format json --max-error 2");
  ASSERT_EQ(v.exit_code, 0) << v.err << v.out;
  const auto j = nlohmann::json::parse(v.out);
  EXPECT_EQ(j["method"], "IDIM-LS");
  ASSERT_EQ(j["records"].size(), 1u);
  const auto& rec = j["records"][0];
  EXPECT_LT(rec["force_relative_error_pct"].get<double>(), 2.0);  // other motion, same exact model
  EXPECT_GT(rec["force_fit_percent"].get<double>(), 98.0);
  EXPECT_TRUE(rec["closed_loop"].is_null());  // no controller: section
  EXPECT_TRUE(j["pass"].get<bool>());
  EXPECT_NEAR(j["parameters"]["J"]["value"].get<double>(), kJ, 0.01 * kJ);
  // A threshold the record cannot meet: exit 1, still a report.
  const auto fail = run_jointdyn("validate " + fit + " --data " + f.test + " --max-error 0.0001");
  EXPECT_EQ(fail.exit_code, 1) << fail.err;
  EXPECT_NE(fail.out.find("FAIL"), std::string::npos) << fail.out;
}

TEST(CliMechanical, FixedParameterAndAsymmetricFriction) {
  const Files f = make_files(experiment_yaml("  friction: {asymmetric: true, offset: false}\n"));
  const auto r = run_jointdyn("fit " + f.config + " --data " + f.train + " --format json --fix J=0.02");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["parameters"]["J"]["value"].get<double>(), 0.02);
  EXPECT_TRUE(j["parameters"]["J"]["fixed"].get<bool>());
  for (const char* p : {"B_pos", "Fc_pos", "B_neg", "Fc_neg"}) EXPECT_TRUE(j["parameters"].contains(p)) << p;
  // Symmetric truth with an offset: Fc_pos - offset and Fc_neg + offset, B on both sides.
  EXPECT_NEAR(j["parameters"]["B_pos"]["value"].get<double>(), kB, 0.02 * kB);
  EXPECT_NEAR(j["parameters"]["B_neg"]["value"].get<double>(), kB, 0.02 * kB);
  EXPECT_NEAR(j["parameters"]["Fc_pos"]["value"].get<double>(), kFc + kOffset, 0.02 * kFc);
  EXPECT_NEAR(j["parameters"]["Fc_neg"]["value"].get<double>(), kFc - kOffset, 0.02 * kFc);
  const auto bad = run_jointdyn("fit " + f.config + " --data " + f.train + " --fix Jm=1");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--fix Jm=1"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("did you mean 'J'"), std::string::npos) << bad.err;
}

// Bad input: exit 2, the message names file:line and the field, and --out is not written.
void expect_bad(const std::string& args, const std::string& where, const std::string& what, const std::string& out) {
  const auto r = run_jointdyn(args + " --out " + out);
  EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err << r.out;
  EXPECT_NE(r.err.find(where), std::string::npos) << "expected '" << where << "' in: " << r.err;
  EXPECT_NE(r.err.find(what), std::string::npos) << "expected '" << what << "' in: " << r.err;
  EXPECT_FALSE(exists(out)) << out << " was written";
}

TEST(CliMechanical, BadConfigsAreInputErrorsAtTheirLine) {
  {
    const Files f = make_files(experiment_yaml("  decimaton: 10\n"));
    expect_bad("fit " + f.config + " --data " + f.train, "exp.yaml:15:3", "did you mean 'decimation'", f.dir + "/o.yaml");
  }
  {
    const Files f = make_files(experiment_yaml("", "600"));
    expect_bad("fit " + f.config + " --data " + f.train, "exp.yaml:13:16", "Nyquist", f.dir + "/o.yaml");
  }
  {
    const Files f = make_files(experiment_yaml("  friction: {asymmetric: true, offset: true}\n"));
    expect_bad("fit " + f.config + " --data " + f.train, "exp.yaml:15:", "collinear", f.dir + "/o.yaml");
  }
  {
    std::string y = experiment_yaml();
    y.replace(y.find("input: current"), 14, "input: curent");
    const Files f = make_files(y);
    expect_bad("fit " + f.config + " --data " + f.train, "exp.yaml:4:10", "did you mean 'current'", f.dir + "/o.yaml");
  }
  {
    std::string y = experiment_yaml();
    y.replace(y.find("  drive_gain: 0.5\n"), 18, "");
    const Files f = make_files(y);
    expect_bad("fit " + f.config + " --data " + f.train, "exp.yaml:3:", "drive_gain", f.dir + "/o.yaml");
  }
  {
    std::string y = experiment_yaml();
    y.replace(y.find("position_unit: deg"), 18, "position_unit: m");
    const Files f = make_files(y);
    expect_bad("fit " + f.config + " --data " + f.train, "exp.yaml:6:", "revolute joint", f.dir + "/o.yaml");
  }
}

TEST(CliMechanical, BadRecordsAreInputErrorsAtTheirLine) {
  const Files f = make_files(experiment_yaml());
  {
    const std::string csv = write_temp("renamed.csv", "t_s,angle_deg,current_A\n0,0,0\n0.001,0,0\n");
    expect_bad("fit " + f.config + " --data " + csv, "renamed.csv:1", "no column 'time_s'", f.dir + "/o.yaml");
    EXPECT_NE(run_jointdyn("fit " + f.config + " --data " + csv).err.find("did you mean 't_s'"), std::string::npos);
  }
  {
    const std::string csv = write_temp("jitter.csv", synthetic_csv(0.4, 1.3, 3000, false));
    expect_bad("fit " + f.config + " --data " + csv, "jitter.csv:1502", "uniform sampling", f.dir + "/o.yaml");
  }
  {
    const std::string csv = write_temp("short.csv", synthetic_csv(0.4, 1.3, 40));
    expect_bad("fit " + f.config + " --data " + csv, "short.csv:41", "needs at least", f.dir + "/o.yaml");
  }
  {
    std::string text = synthetic_csv(0.4, 1.3, 3000);
    const size_t at = text.find('\n', text.find('\n', text.find('\n') + 1) + 1);  // end of line 3
    text.insert(at + 1, "0.0025,1.2.3,0\n");
    const std::string csv = write_temp("garbage.csv", text);
    expect_bad("fit " + f.config + " --data " + csv, "garbage.csv:4", "angle_deg", f.dir + "/o.yaml");
  }
  {
    std::string text = synthetic_csv(0.4, 1.3, 3000);
    text += "0.0001,0,0\n";  // time goes back
    const std::string csv = write_temp("back.csv", text);
    expect_bad("fit " + f.config + " --data " + csv, "back.csv:3002", "does not increase", f.dir + "/o.yaml");
  }
}

TEST(CliMechanical, ValidateNeedsAMechanicalFitResult) {
  const Files f = make_files(experiment_yaml());
  // The experiment config itself is not a fit result.
  expect_bad("validate " + f.config + " --data " + f.test, "exp.yaml", "no 'fit:' section", f.dir + "/r.txt");
  // A joint model is validated by simulation: the mechanical record's columns do not map.
  expect_bad("validate configs/paper_joint1.yaml --data " + f.test, "test.csv:1", "angle_deg", f.dir + "/r.txt");
  const std::string fit = f.dir + "/fit.yaml";
  ASSERT_EQ(run_jointdyn("fit " + f.config + " --data " + f.train + " --out " + fit).exit_code, 0);
  std::string text = slurp(fit);
  text.replace(text.find("    Fc: {value:"), 15, "    Fk: {value:");
  const std::string broken = f.dir + "/broken.yaml";
  std::ofstream(broken) << text;
  expect_bad("validate " + broken + " --data " + f.test, "broken.yaml:", "fit.parameters.Fc", f.dir + "/r.txt");
  // A FIT.yaml written before the shared vocabulary (fit.params) still validates.
  std::string old = slurp(fit);
  old.replace(old.find("  parameters:\n"), 14, "  params:\n");
  const std::string legacy = f.dir + "/legacy.yaml";
  std::ofstream(legacy) << old;
  const auto v = run_jointdyn("validate " + legacy + " --data " + f.test + " --format json");
  ASSERT_EQ(v.exit_code, 0) << v.err;
  EXPECT_NEAR(nlohmann::json::parse(v.out)["parameters"]["J"]["value"].get<double>(), kJ, 0.01 * kJ);
}

// A voltage-driven model fitted on one bundled record (datasets/README.md gives the truth)
// predicts another record of the same joint by simulation.
TEST(CliValidate, VoltageDrivenFitPredictsAnotherRecord) {
  const std::string dir = temp_dir(), fit = dir + "/servo_fit.yaml", out = dir + "/report.json";
  const auto f = run_jointdyn("fit --data datasets/servo_prbs.csv --out " + fit);
  ASSERT_EQ(f.exit_code, 0) << f.err;
  const auto v = run_jointdyn("validate " + fit + " --data datasets/servo_step.csv --format json --out " + out);
  ASSERT_EQ(v.exit_code, 0) << v.err;
  const auto j = nlohmann::json::parse(slurp(out));
  const auto& ch = j["records"][0]["channels"];
  ASSERT_TRUE(ch.contains("position")) << v.out;
  EXPECT_GT(ch["position"]["fit_percent"].get<double>(), 99.0);
  EXPECT_GT(ch["current"]["fit_percent"].get<double>(), 95.0);
  // The wrong model (the paper's joint I) does not predict this servo.
  const auto w = run_jointdyn("validate configs/paper_joint1.yaml --data datasets/servo_step.csv --format json "
                              "--max-error 5");
  EXPECT_EQ(w.exit_code, 1) << w.err;
  EXPECT_FALSE(nlohmann::json::parse(w.out)["pass"].get<bool>());
}

TEST(CliMechanical, HelpTeachesWithExamples) {
  const auto r = run_jointdyn("validate --help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("jointdyn validate emps_fit.yaml --data"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--max-error"), std::string::npos);
}

}  // namespace
}  // namespace jointdyn::test
