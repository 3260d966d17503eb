// `jointdyn report ARM_CONFIG --data LOG.csv` (issue 25 item 6): the arm identification's page.
// A synthetic PUMA log (tests/arm_log_util.hpp): the page's sections, torque charts whose
// residual is the fit's, figures equal to `fit --format json`'s numbers; a log that moves one
// joint only: the verdict "partly", exit 1, the JSON's warning naming what is not identifiable.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <regex>

#include "arm_log_util.hpp"
#include "core/error.hpp"
#include "io/config/arm_config.hpp"
#include "pipeline/report_arm.hpp"

using namespace jointdyn;

namespace {

const std::string kPuma = std::string(JOINTDYN_SOURCE_DIR) + "/configs/puma560.yaml";

std::string write_puma_log(const std::string& name, const std::vector<bool>& moving) {
  const io::ArmConfig cfg = io::load_arm_config(kPuma);
  const model::ArmDynamics dyn(cfg.arm);
  test::ArmFriction fr;
  fr.fv = Eigen::Vector3d(5.8, 9.5, 4.0), fr.fc = Eigen::Vector3d(2.0, 3.0, 1.5), fr.offset = Eigen::Vector3d(0.5, -1.0, 0.3);
  test::ArmLogOptions lo;
  lo.duration_s = 10.0;
  lo.noise_Nm = 0.5;
  lo.moving = moving;
  const std::string csv = test::arm_log_csv(test::synthetic_arm_log(dyn, fr, lo),
                                            {"time_s", "joint1_position_rad", "joint1_torque_Nm", "joint2_position_rad",
                                             "joint2_torque_Nm", "joint3_position_rad", "joint3_torque_Nm"});
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << csv;
  return path;
}

pipeline::ReportRequest request(const std::string& log) {
  pipeline::ReportRequest q;
  q.config = kPuma;
  q.data = {log};
  q.command_line = "jointdyn report";
  q.version = "jointdyn test";
  return q;
}

const io::ReportSection* section(const io::HtmlReport& p, const std::string& id) {
  for (const auto& s : p.sections)
    if (s.id == id) return &s;
  return nullptr;
}

double page_value(const std::string& html, const std::string& key) {
  const std::regex re("data-key=\"" + std::regex_replace(key, std::regex("\\."), "\\.") + "\" data-value=\"([^\"]+)\"");
  std::smatch m;
  return std::regex_search(html, m, re) ? std::stod(m[1]) : std::nan("");
}

}  // namespace

TEST(ReportArm, PumaPageShowsResidualsBaseParametersAndConsistentSet) {
  const pipeline::ReportRequest q = request(write_puma_log("puma_report.csv", {}));
  ASSERT_TRUE(pipeline::is_arm_report_request(q));
  const pipeline::ArmReportRun r = pipeline::run_arm_report(q);
  ASSERT_EQ(r.exit_code(), 0) << r.fit.fit.message;
  ASSERT_EQ(r.page.verdicts.size(), 3u);
  EXPECT_EQ(r.page.verdicts[0].id, "identifiability");
  EXPECT_EQ(r.page.verdicts[0].answer, "yes");
  EXPECT_EQ(r.page.verdicts[1].answer, "yes");  // every joint above 90 % fit
  EXPECT_EQ(r.page.verdicts[2].answer, "yes");  // the consistent set within 1 % of the base solution
  for (const char* id : {"arm-residuals", "base-parameters", "consistent-parameters", "arm-signals"})
    EXPECT_NE(section(r.page, id), nullptr) << id;
  // Per joint a torque chart and its residual; the residual's rms is the fit's rms error (the same rows).
  const io::ReportSection* res = section(r.page, "arm-residuals");
  ASSERT_NE(res, nullptr);
  ASSERT_EQ(res->charts.size(), 6u);
  EXPECT_EQ(res->charts[0].id, "arm-0-joint1");
  EXPECT_EQ(res->charts[5].id, "arm-0-joint3-residual");
  for (size_t j = 0; j < 3; ++j) {
    const auto& y = res->charts[2 * j + 1].series.at(0).y;
    double ss = 0.0;
    for (double v : y) ss += v * v;
    const double rms = std::sqrt(ss / static_cast<double>(y.size()));
    EXPECT_NEAR(rms, r.fit.fit.joints[j].rms_error_Nm, 1e-9 * rms) << "joint " << j + 1;
    EXPECT_EQ(y.size(), r.fit.fit.rows_used);
  }
  // The figures are the fit JSON's numbers, under its paths.
  const io::Json fj = pipeline::arm_fit_json(r.fit);
  EXPECT_EQ(page_value(r.html, "fit.condition_number"), fj["condition_number"].get<double>());
  EXPECT_EQ(page_value(r.html, "fit.base_parameters.16.value"), fj["base_parameters"][16]["value"].get<double>());
  EXPECT_EQ(page_value(r.html, "fit.base_parameters.16.std"), fj["base_parameters"][16]["std"].get<double>());
  EXPECT_EQ(page_value(r.html, "fit.joints.2.fit_pct"), fj["joints"][2]["fit_pct"].get<double>());
  EXPECT_EQ(page_value(r.html, "fit.consistent_parameters.links.1.mass_kg"),
            fj["consistent_parameters"]["links"][1]["mass_kg"].get<double>());
  EXPECT_NEAR(fj["base_parameters"][16]["value"].get<double>(), 2.0, 4.0 * fj["base_parameters"][16]["std"].get<double>());  // joint1.Fc
  const io::Json j = pipeline::arm_report_json(r, "out.html");
  EXPECT_EQ(j["kind"], "arm_identification");
  EXPECT_EQ(j["identifiable_count"], 25);
  EXPECT_EQ(j["base_parameter_count"], 25);
  for (const auto& w : j["warnings"]) EXPECT_EQ(w.get<std::string>().find("Not identifiable"), std::string::npos) << w;
}

TEST(ReportArm, LogMovingOneJointIsPartlyIdentifiable) {
  const pipeline::ArmReportRun r = pipeline::run_arm_report(request(write_puma_log("puma_poor.csv", {true, false, false})));
  EXPECT_EQ(r.exit_code(), 1);
  EXPECT_EQ(r.page.verdicts[0].answer, "partly");
  const io::Json j = pipeline::arm_report_json(r, "out.html");
  EXPECT_EQ(j["exit_code"], 1);
  const int ids = j["identifiable_count"].get<int>();
  EXPECT_GT(ids, 0);
  EXPECT_LT(ids, 25);
  ASSERT_FALSE(j["warnings"].empty());
  EXPECT_EQ(j["warnings"][0].get<std::string>().rfind("Not identifiable from these data", 0), 0u) << j["warnings"][0];
  // The table marks exactly the others, and the combinations the log does determine are listed.
  const io::ReportSection* b = section(r.page, "base-parameters");
  ASSERT_NE(b, nullptr);
  int marked = 0;
  for (const auto& row : b->tables.at(0).rows) marked += row.at(5).text == "NOT identifiable";
  EXPECT_EQ(marked, 25 - ids);
  ASSERT_EQ(b->tables.size(), 2u);
  EXPECT_EQ(b->tables[1].id, "arm-combinations-table");
  EXPECT_FALSE(b->tables[1].rows.empty());
}

TEST(ReportArm, DesignFlagsAreRefused) {
  pipeline::ReportRequest q = request(write_puma_log("puma_flags.csv", {}));
  q.preset = "paper";
  EXPECT_THROW(pipeline::run_arm_report(q), InputError);
  q.preset.clear();
  q.vary = {"B=1e-5:10"};
  EXPECT_THROW(pipeline::run_arm_report(q), InputError);
}
