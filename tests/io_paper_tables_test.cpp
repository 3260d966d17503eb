// The paper's Tables 3 and 4, from configs/paper_joint{1,2}.yaml, and the exact closed forms of
// ../shared/paper/NOTES.md. Printed values are the paper's; jointdyn's are computed exactly.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/loop_report.hpp"
#include "io/config/model_config.hpp"

using namespace jointdyn;

namespace {
struct Row {
  double B, gm_dB, pm_deg, peak_dB;  // pm_deg NaN where the paper prints "-"
};
// Table 3 (joint I) and Table 4 (joint II), as printed.
const Row kTable3[] = {{10, 128, NAN, 352},        {0.1, 65.5, 89.8, 392},   {0.01, 46.9, 78.5, 409},
                       {0.001, 37.9, 42.3, 418},   {0.00001, 35.9, 34.6, 420}};
const Row kTable4[] = {{10, 148, NAN, 343},        {0.1, 88.6, 90, 383},     {0.01, 68.5, 87.8, 402},
                       {0.001, 52.5, 44.3, 418},   {0.00001, 45, 19.7, 426}};

std::string cfg(const char* name) { return std::string(JOINTDYN_SOURCE_DIR) + "/configs/" + name; }

void check_table(const char* config, const Row* rows, size_t n, const char* label) {
  io::ModelConfig c = io::load_model_config(cfg(config));
  ASSERT_TRUE(c.sweep.has_value());
  ASSERT_EQ(c.sweep->values.size(), n);
  for (size_t i = 0; i < n; ++i) {
    EXPECT_EQ(c.sweep->values[i], rows[i].B) << label << " row " << i;
    model::JointParams p = c.joints[0];
    io::set_joint_param(&p, "B", rows[i].B);
    const auto g = analysis::open_loop({p, c.analysis});
    const auto r = analysis::analyze(g, c.analysis.margins, c.analysis.peak);
    EXPECT_NEAR(r.margins.gm_dB, rows[i].gm_dB, 0.5) << label << " B=" << rows[i].B;
    EXPECT_NEAR(r.peak.value_dB, rows[i].peak_dB, 0.5) << label << " B=" << rows[i].B;
    if (!std::isnan(rows[i].pm_deg)) {
      EXPECT_NEAR(r.margins.pm_deg, rows[i].pm_deg, 0.1) << label << " B=" << rows[i].B;
    } else {
      // The paper's "-": the crossing is below its plot's 0.01 rad/s. Exactly: PM = 90 deg there,
      // and with the band of the plot it is not reported.
      EXPECT_NEAR(r.margins.pm_deg, 90.0, 0.05) << label;
      EXPECT_LT(r.margins.wp_rad_s, 1e-2) << label;
      analysis::MarginOptions band = c.analysis.margins;
      band.band_lo_rad_s = 1e-2;
      band.band_hi_rad_s = 1e5;
      EXPECT_TRUE(std::isinf(analysis::stability_margins(g, band).pm_deg)) << label;
    }
  }
}

// Closed forms (NOTES.md): a3 = J L, a2 = J R + B L, a1 = B R + Ke Kt; wg = sqrt(a1/a3),
// GM = a1 a2 / (a3 Kt); wp^2 = positive root of a3^2 x^3 + (a2^2 - 2 a1 a3) x^2 + a1^2 x - Kt^2.
void check_closed_forms(const char* config, const char* label) {
  io::ModelConfig c = io::load_model_config(cfg(config));
  for (double B : {10.0, 0.1, 0.01, 0.001, 1e-5, 3.3e-4}) {
    model::JointParams p = c.joints[0];
    io::set_joint_param(&p, "B", B);
    const auto m = model::lump(p);
    const double a3 = m.J * m.L, a2 = m.J * m.R + m.B * m.L, a1 = m.B * m.R + m.Kb * m.Kt, Kt = m.Kt;
    const auto g = analysis::open_loop({p, c.analysis});
    const auto mg = analysis::stability_margins(g);
    EXPECT_NEAR(mg.wg_rad_s / std::sqrt(a1 / a3), 1.0, 1e-9) << label << " B=" << B;
    EXPECT_NEAR(mg.gm / (a1 * a2 / (a3 * Kt)), 1.0, 1e-9) << label << " B=" << B;
    // wp by bisection on the cubic in x (monotone increasing for x > 0 here).
    auto f = [&](double x) { return ((a3 * a3 * x + (a2 * a2 - 2 * a1 * a3)) * x + a1 * a1) * x - Kt * Kt; };
    double lo = 0, hi = 1e12;
    for (int i = 0; i < 400; ++i) {
      const double mid = 0.5 * (lo + hi);
      (f(mid) < 0 ? lo : hi) = mid;
    }
    const double wp = std::sqrt(0.5 * (lo + hi));
    EXPECT_NEAR(mg.wp_rad_s / wp, 1.0, 1e-9) << label << " B=" << B;
    // PM = 180 - arg D(jwp), D(jw) = -a2 w^2 + j (a1 w - a3 w^3).
    const double pm = 180.0 - std::atan2(a1 * wp - a3 * wp * wp * wp, -a2 * wp * wp) * 180.0 / M_PI;
    EXPECT_NEAR(mg.pm_deg, pm, 1e-7) << label << " B=" << B;
    const auto pk = analysis::peak_gain(g);
    EXPECT_NEAR(pk.value_dB, 20 * std::log10(Kt / a1) + 400.0, 1e-9) << label;
  }
}
}  // namespace

TEST(PaperTables, Table3JointI) { check_table("paper_joint1.yaml", kTable3, 5, "Table 3"); }
TEST(PaperTables, Table4JointII) { check_table("paper_joint2.yaml", kTable4, 5, "Table 4"); }
TEST(PaperTables, ClosedFormsJointI) { check_closed_forms("paper_joint1.yaml", "joint I"); }
TEST(PaperTables, ClosedFormsJointII) { check_closed_forms("paper_joint2.yaml", "joint II"); }

TEST(PaperTables, PaperRuleVerdictsMatchThePaper) {
  // Joint I: B = 0.1, 0.01, 0.001 satisfy the rule; 10 (no PM in the plot band) and 1e-5 (PM < GM) fail.
  // Joint II: only 0.1 and 0.01 satisfy it.
  const bool expect1[] = {false, true, true, true, false};
  const bool expect2[] = {false, true, true, false, false};
  for (int t = 0; t < 2; ++t) {
    io::ModelConfig c = io::load_model_config(cfg(t == 0 ? "paper_joint1.yaml" : "paper_joint2.yaml"));
    c.analysis.margins.band_lo_rad_s = 1e-2;  // as read off the paper's plots
    c.analysis.margins.band_hi_rad_s = 1e5;
    for (size_t i = 0; i < 5; ++i) {
      model::JointParams p = c.joints[0];
      io::set_joint_param(&p, "B", c.sweep->values[i]);
      const auto r = analysis::analyze(analysis::open_loop({p, c.analysis}), c.analysis.margins, c.analysis.peak);
      EXPECT_EQ(analysis::paper_rule(r), (t == 0 ? expect1 : expect2)[i]) << "joint " << t + 1 << " row " << i;
    }
  }
}
