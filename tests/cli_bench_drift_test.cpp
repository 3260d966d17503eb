// tests/cli_bench_drift_test.cpp: `jointdyn bench MANIFEST --baseline` on a generated fleet (issue
// 16): a +15 % drift of one joint's B exits 1 naming that joint and "B" with the change in % and
// sigma at 4 significant digits; --drift-sigma / --drift-rel and the manifest's defaults: set the
// limits; a baseline without the estimate columns loads and says once that drift is not checked.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <regex>

#include "cli_util.hpp"
#include "fleet_util.hpp"
#include "io/data/suite_results.hpp"
#include "io/text/text.hpp"

namespace jointdyn::test {
namespace {

//! A month of a 4-joint fleet (one joint per motor type) with a MANIFEST.yaml (extra defaults: lines).
std::string fleet_month(unsigned month, const std::map<std::string, double>& scale, const std::string& defaults = "") {
  const std::string dir = temp_dir();
  const auto fleet = make_fleet(4, 1);
  write_fleet_month(dir, fleet, month, scale);
  std::ofstream m(dir + "/MANIFEST.yaml");
  if (!defaults.empty()) m << "defaults:\n" << defaults;
  m << "datasets:\n";
  for (const auto& j : fleet) m << "  - data: " << j.id << ".csv\n";
  return dir;
}

size_t count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

class BenchDriftCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    base_ = new std::string(temp_dir() + "/base.csv");
    const auto r = run_jointdyn("bench " + fleet_month(0, {}) + " --quiet --out " + *base_);
    ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
    drifted_ = new std::string(fleet_month(1, {{"m3_1", 1.15}}));
  }
  static void TearDownTestSuite() {
    delete base_;
    delete drifted_;
  }
  static std::string* base_;
  static std::string* drifted_;
};
std::string* BenchDriftCli::base_ = nullptr;
std::string* BenchDriftCli::drifted_ = nullptr;

TEST_F(BenchDriftCli, ADriftedJointExitsOneWithFieldBAndTheChangeInPercentAndSigma) {
  auto r = run_jointdyn("bench " + *drifted_ + " --quiet --baseline " + *base_ + " --format json");
  ASSERT_EQ(r.exit_code, 1) << r.out << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto& regs = j["baseline"]["regressions"];
  ASSERT_FALSE(regs.empty());
  bool b = false;
  for (const auto& f : regs) {
    EXPECT_EQ(f["id"], "m3_1") << f.dump();
    if (f["field"] == "B") {
      b = true;
      EXPECT_GT(f["z"].get<double>(), 5.0);
      EXPECT_NEAR(f["rel"].get<double>(), 0.15, 0.03);
      // JSON keeps full precision; the why is for people.
      EXPECT_GT(f["baseline"].get<std::string>().size(), 8u) << f.dump();
      EXPECT_TRUE(std::regex_search(f["why"].get<std::string>(),
                                    std::regex(R"(^B: \d\.\d{3}e-\d -> \d\.\d{3}e-\d )"
                                               R"(\(\+1\d\.\d %, \d+(\.\d+)? sigma; limits 2 % and 5 sigma\)$)")))
          << f["why"];
    }
  }
  EXPECT_TRUE(b) << regs.dump(2);
  EXPECT_EQ(j["baseline"]["drift_compared"], 4);
  EXPECT_EQ(j["baseline"]["largest_drift"].size(), 4u);

  // The table prints the same line, and no 17-digit number anywhere in the comparison.
  r = run_jointdyn("bench " + *drifted_ + " --quiet --baseline " + *base_);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find("  REGRESSION m3_1 B: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("drift: 4 dataset(s); largest change m3_1 "), std::string::npos) << r.out;
  const std::string cmp = r.out.substr(r.out.find("baseline "));
  EXPECT_FALSE(std::regex_search(cmp, std::regex(R"(\d\.?\d{8,})"))) << cmp;
}

TEST_F(BenchDriftCli, FlagsAndTheManifestSetTheLimits) {
  // 15 % is under a manifest's 50 %; --drift-rel on the command line wins over the manifest.
  const std::string lax = fleet_month(1, {{"m3_1", 1.15}}, "  drift_rel: 0.5\n  drift_sigma: 5\n");
  auto r = run_jointdyn("bench " + lax + " --quiet --baseline " + *base_);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("estimates (J B R L Kt Ke b0 a1 a0 dc_gain tau1 tau2): 50 % and 5 sigma;"), std::string::npos)
      << r.out;
  r = run_jointdyn("bench " + lax + " --quiet --baseline " + *base_ + " --drift-rel 0.02");
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  r = run_jointdyn("bench " + *drifted_ + " --quiet --baseline " + *base_ + " --drift-sigma 1e6");
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;

  // Refused with exit 2: a drift flag without --baseline, a bad value, a bad manifest value.
  r = run_jointdyn("bench " + *drifted_ + " --quiet --drift-sigma 3");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--baseline"), std::string::npos) << r.err;
  r = run_jointdyn("bench " + *drifted_ + " --quiet --baseline " + *base_ + " --drift-rel -1");
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  const std::string bad = fleet_month(1, {}, "  drift_sigma: 0\n");
  r = run_jointdyn("bench " + bad + " --quiet --baseline " + *base_);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("MANIFEST.yaml:2"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("defaults.drift_sigma"), std::string::npos) << r.err;
}

TEST_F(BenchDriftCli, ABaselineWithoutEstimateColumnsLoadsAndSaysOnceThatDriftIsNotChecked) {
  // The results file as an older jointdyn wrote it: without the drift block.
  const std::string csv = slurp(*base_);
  const auto& names = io::suite_columns();
  std::string old;
  for (const auto& line : io::split(csv.substr(0, csv.size() - 1), '\n')) {
    const auto cells = io::split(line, ',');  // no cell of these rows holds a comma
    std::string kept;
    for (size_t k = 0; k < cells.size(); ++k)
      if (!io::is_estimate_column(names[k])) kept += (kept.empty() ? "" : ",") + cells[k];
    old += kept + "\n";
  }
  const std::string old_path = write_temp("old.csv", old);
  const auto r = run_jointdyn("bench " + *drifted_ + " --quiet --baseline " + old_path);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_EQ(count(r.out, "drift not checked"), 1u) << r.out;
  EXPECT_NE(r.out.find("drift not checked for 4 dataset(s)"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace jointdyn::test
