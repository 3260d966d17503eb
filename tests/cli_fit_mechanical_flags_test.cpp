// tests/cli_fit_mechanical_flags_test.cpp: every `jointdyn fit` flag on a current-driven
// (IDIM-LS) config either applies or is refused with exit 2 naming the flag and why, writing no
// output; the ones that apply (--loss by IRLS, --loss-scale, --report, -q, --print-config) do.
// Synthetic records with known truth, so no recording is needed.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_util.hpp"

namespace jointdyn::test {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kJ = 0.02, kB = 0.15, kFc = 0.3, kOffset = 0.05, kKt = 0.5;

// q(t) in degrees, i = (J q'' + B q' + Fc sign(q') + offset) / Kt, and every `spike_every` rows a
// +spike_A glitch on the logged current (0: none).
std::string record_csv(int spike_every = 0, double spike_A = 0.0) {
  std::ostringstream s;
  s.precision(12);
  s << "time_s,angle_deg,current_A\n";
  for (int k = 0; k < 10000; ++k) {
    const double t = k * 1e-3, w1 = 2 * kPi * 0.4, w2 = 2 * kPi * 1.3;
    const double q = 0.8 * std::sin(w1 * t) + 0.2 * std::sin(w2 * t + 0.4);
    const double qd = 0.8 * w1 * std::cos(w1 * t) + 0.2 * w2 * std::cos(w2 * t + 0.4);
    const double qdd = -0.8 * w1 * w1 * std::sin(w1 * t) - 0.2 * w2 * w2 * std::sin(w2 * t + 0.4);
    double i = (kJ * qdd + kB * qd + kFc * (qd > 0 ? 1 : qd < 0 ? -1 : 0) + kOffset) / kKt;
    if (spike_every > 0 && k % spike_every == 0) i += spike_A;
    s << t << "," << q * 180.0 / kPi << "," << i << "\n";
  }
  return s.str();
}

const char* kConfig =
    "experiment:\n"
    "  name: synthetic\n"
    "  input: current\n"
    "  drive_gain: 0.5\n"
    "  position_unit: deg\n"
    "  columns: {time: time_s, position: angle_deg, input: current_A}\n"
    "  filter: {order: 4, cutoff_Hz: 50}\n"
    "  decimation: 1\n";

struct Files {
  std::string dir, config, record;
};
Files make_files(const std::string& csv = record_csv(), const std::string& yaml = kConfig) {
  Files f;
  f.dir = temp_dir();
  f.config = f.dir + "/exp.yaml";
  f.record = f.dir + "/rec.csv";
  std::ofstream(f.config) << yaml;
  std::ofstream(f.record) << csv;
  return f;
}

bool exists(const std::string& p) { return std::ifstream(p).good(); }

TEST(CliFitMechanicalFlags, VoltageOnlyFlagsAreRefusedNamingTheFlag) {
  const Files f = make_files();
  const std::pair<const char*, const char*> cases[] = {
      {"--initial", "--initial J=0.1"},     {"--bound", "--bound B=0.01:1"},  {"--untie-ke", "--untie-ke"},
      {"--estimate-x0", "--estimate-x0"},   {"--estimate-offsets", "--estimate-offsets"},
      {"--remove-mean", "--remove-mean"},   {"--starts", "--starts 3"},       {"--seed", "--seed 4"},
      {"--gear-ratio", "--gear-ratio 10"},
  };
  for (const auto& [flag, args] : cases) {
    const std::string out = f.dir + "/fit.yaml", report = f.dir + "/report.txt";
    const auto r = run_jointdyn("fit " + f.config + " --data " + f.record + " " + args + " --out " + out +
                                " --report " + report);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err << r.out;
    EXPECT_NE(r.err.find(std::string(flag) + " does not apply to a current-driven (IDIM-LS) fit: "), std::string::npos)
        << args << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << args << ": " << r.out;
    EXPECT_FALSE(exists(out)) << args;
    EXPECT_FALSE(exists(report)) << args;
  }
}

TEST(CliFitMechanicalFlags, LossScaleWithoutARobustLossIsRefusedOnBothPaths) {
  const Files f = make_files();
  const auto m = run_jointdyn("fit " + f.config + " --data " + f.record + " --loss-scale 2");
  EXPECT_EQ(m.exit_code, 2) << m.err;
  EXPECT_NE(m.err.find("--loss-scale applies to a robust loss"), std::string::npos) << m.err;
  const auto v = run_jointdyn("fit --data datasets/servo_step.csv --loss-scale 2 -q");
  EXPECT_EQ(v.exit_code, 2) << v.err;
  EXPECT_NE(v.err.find("--loss-scale applies to a robust loss"), std::string::npos) << v.err;
}

TEST(CliFitMechanicalFlags, HuberLossIsAppliedByIrlsAndResistsOutliers) {
  const Files f = make_files(record_csv(40, 2.0));  // 2.5 % of the rows with +1 N m glitches
  const auto ls = run_jointdyn("fit " + f.config + " --data " + f.record + " --format json -q");
  const auto hu = run_jointdyn("fit " + f.config + " --data " + f.record + " --format json -q --loss huber "
                               "--loss-scale 2");
  ASSERT_EQ(ls.exit_code, 0) << ls.err;
  ASSERT_EQ(hu.exit_code, 0) << hu.err;
  const auto jl = nlohmann::json::parse(ls.out), jh = nlohmann::json::parse(hu.out);
  EXPECT_EQ(jl["solver"]["loss"], "squared");
  EXPECT_TRUE(jl["solver"]["loss_scale"].is_null());
  EXPECT_EQ(jh["solver"]["loss"], "huber");
  EXPECT_EQ(jh["solver"]["loss_scale"].get<double>(), 2.0);
  EXPECT_GE(jh["solver"]["irls_iterations"].get<int>(), 1);
  const double ls_err = std::abs(jl["parameters"]["offset"]["value"].get<double>() - kOffset);
  const double hu_err = std::abs(jh["parameters"]["offset"]["value"].get<double>() - kOffset);
  EXPECT_GT(ls_err, 0.01) << "the glitches should bias the squared loss's offset";
  EXPECT_LT(hu_err, 0.3 * ls_err) << "huber offset error " << hu_err << " vs squared " << ls_err;
}

TEST(CliFitMechanicalFlags, ReportQuietAndOutApply) {
  const Files f = make_files();
  const std::string out = f.dir + "/fit.yaml", report = f.dir + "/report.json";
  const auto r = run_jointdyn("fit " + f.config + " --data " + f.record + " -q --format json --out " + out +
                              " --report " + report);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << "-q should silence stderr: " << r.err;
  EXPECT_EQ(slurp(report), r.out);
  const auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"status", "message", "parameters", "not_identifiable", "identifiable", "undetermined",
                        "fit_percent", "rms", "solver", "data", "config", "method"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_FALSE(j.contains("params"));
  EXPECT_TRUE(j["fit_percent"].contains("force"));
  for (const char* k : {"value", "std", "identifiable", "fixed", "unit"}) EXPECT_TRUE(j["parameters"]["J"].contains(k)) << k;
  const std::string yaml = slurp(out);
  EXPECT_NE(yaml.find("  parameters:\n"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("  loss: squared\n"), std::string::npos) << yaml;
  // Without -q: the progress line and where FIT.yaml went.
  const auto loud = run_jointdyn("fit " + f.config + " --data " + f.record + " --out " + out);
  ASSERT_EQ(loud.exit_code, 0) << loud.err;
  EXPECT_NE(loud.err.find("IDIM-LS"), std::string::npos) << loud.err;
  EXPECT_NE(loud.err.find("wrote " + out), std::string::npos) << loud.err;
}

TEST(CliFitMechanicalFlags, PrintConfigShowsTheLossAndFixOrigins) {
  const Files f = make_files();
  const auto r = run_jointdyn("fit " + f.config + " --print-config --loss cauchy --fix J=0.02");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("loss = cauchy"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("cli (--loss)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("fix.J = 0.02"), std::string::npos) << r.out;
}

TEST(CliFitMechanicalFlags, SeveralRecordsAndVoltageSectionsAreRefused) {
  const Files f = make_files();
  const auto two = run_jointdyn("fit " + f.config + " --data " + f.record + " --data " + f.record);
  EXPECT_EQ(two.exit_code, 2) << two.err;
  EXPECT_NE(two.err.find("takes one record"), std::string::npos) << two.err;
  // An identify: section would be read by nobody: refused at its line.
  const Files g = make_files(record_csv(), std::string(kConfig) + "identify:\n  loss: huber\n");
  const auto r = run_jointdyn("fit " + g.config + " --data " + g.record);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("exp.yaml:10:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("'identify:' belongs to a voltage-driven fit config"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace jointdyn::test
