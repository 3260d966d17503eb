// The consistent set with a centre-of-mass box per link (issue 25 item 3, arm.identify.com_box_m):
// a synthetic PUMA log (tests/arm_log_util.hpp) whose link 3 has m c_y = 0.336 kg m (the truth's
// 4.8 kg at 0.070 m) determined by the log. A box containing the truth leaves the set where it
// was; a box that caps c_y at 0.03 m puts c_y on that face and, as m c_y is determined, the mass
// near m c_y / 0.03; both sets physical and predicting like the base solution. Bad boxes are
// errors at their line.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "arm_log_util.hpp"
#include "core/error.hpp"
#include "io/config/arm_config.hpp"
#include "pipeline/arm_identify.hpp"

using namespace jointdyn;

namespace {

const std::string kPuma = std::string(JOINTDYN_SOURCE_DIR) + "/configs/puma560.yaml";

// configs/puma560.yaml with `identify:` lines put into its arm: section (after gravity_m_s2).
std::string puma_with(const std::string& name, const std::string& identify) {
  std::ifstream in(kPuma);
  std::stringstream s;
  s << in.rdbuf();
  std::string text = s.str();
  const std::string anchor = "  gravity_m_s2: [0, 0, -9.81]\n";
  const size_t at = text.find(anchor);
  EXPECT_NE(at, std::string::npos);
  text.insert(at + anchor.size(), identify);
  const std::string p = ::testing::TempDir() + "/" + name;
  std::ofstream(p) << text;
  return p;
}

int line_of(const std::string& path, const std::string& needle) {
  std::ifstream in(path);
  std::string l;
  for (int k = 1; std::getline(in, l); ++k)
    if (l.find(needle) != std::string::npos) return k;
  return -1;
}

const std::string& puma_log() {
  static const std::string path = [] {
    const io::ArmConfig cfg = io::load_arm_config(kPuma);
    test::ArmFriction fr;
    fr.fv = Eigen::Vector3d(5.8, 9.5, 4.0), fr.fc = Eigen::Vector3d(2.0, 3.0, 1.5), fr.offset = Eigen::Vector3d(0.5, -1.0, 0.3);
    test::ArmLogOptions lo;
    lo.duration_s = 10.0;
    lo.noise_Nm = 0.5;
    const std::string p = ::testing::TempDir() + "/puma_box_log.csv";
    std::ofstream(p) << test::arm_log_csv(test::synthetic_arm_log(model::ArmDynamics(cfg.arm), fr, lo),
                                          {"time_s", "joint1_position_rad", "joint1_torque_Nm", "joint2_position_rad",
                                           "joint2_torque_Nm", "joint3_position_rad", "joint3_torque_Nm"});
    return p;
  }();
  return path;
}

pipeline::ArmFitRun fit(const std::string& config) {
  pipeline::ArmFitRequest r;
  r.config = config;
  r.data = {puma_log()};
  return pipeline::fit_arm_config(r);
}

struct Link {
  double m;
  Eigen::Vector3d c;
  bool physical;
};
Link link_of(const pipeline::ArmFitRun& run, int l) {
  Link k;
  Eigen::Matrix3d I;
  model::link_inertials(run.consistent.pi.segment<10>(10 * l), &k.m, &k.c, &I);
  const model::InertiaCheck chk = model::check_inertia(k.m, k.c, I);
  k.physical = k.m > 0.0 && !chk.error && chk.message.empty();
  return k;
}

}  // namespace

TEST(ArmComBox, BoxAroundTheTruthKeepsTheSet) {
  const pipeline::ArmFitRun free = fit(kPuma);
  const pipeline::ArmFitRun boxed =
      fit(puma_with("box_truth.yaml", "  identify:\n    com_box_m:\n      link3: {min: [-0.05, 0.0, 0.0], max: [0.05, 0.2, 0.3]}\n"));
  ASSERT_TRUE(free.consistent.ok && boxed.consistent.ok) << boxed.consistent.message;
  const Link a = link_of(free, 2), b = link_of(boxed, 2);
  EXPECT_NEAR(a.c.y(), 0.070, 0.002);  // the truth's, unboxed
  EXPECT_NEAR(b.c.y(), a.c.y(), 1e-3);
  EXPECT_NEAR(b.m, a.m, 0.01 * a.m);
  EXPECT_TRUE(b.physical);
  EXPECT_LT(boxed.consistent.torque_difference_pct, 1.0);
}

TEST(ArmComBox, BoxThatCapsTheCentreMovesItOntoTheFaceAndTheMassWithIt) {
  const std::string cfg = puma_with("box_cap.yaml", "  identify:\n    com_box_m:\n      link3: {min: [-0.05, -0.03, 0.0], max: [0.05, 0.03, 0.3]}\n");
  const pipeline::ArmFitRun run = fit(cfg);
  ASSERT_EQ(pipeline::exit_code(run), 0) << run.fit.message;
  ASSERT_TRUE(run.consistent.ok) << run.consistent.message;
  const Link l3 = link_of(run, 2);
  EXPECT_TRUE(l3.physical);
  for (int a = 0; a < 3; ++a) {
    EXPECT_GE(l3.c[a], (a == 1 ? -0.03 : a == 0 ? -0.05 : 0.0) - 1e-12) << "axis " << a;
    EXPECT_LE(l3.c[a], (a == 1 ? 0.03 : a == 0 ? 0.05 : 0.3) + 1e-12) << "axis " << a;
  }
  EXPECT_NEAR(l3.c.y(), 0.03, 1e-4);  // on the face
  // link3.my, a base parameter on its own, stays near what the log says: m = my / c_y (measured:
  // 10.86 kg against 11.16; the other links must absorb the heavier link 3 and stay physical).
  int my = -1;
  for (int i = 0; i < run.base.count(); ++i)
    if (run.base.combinations[static_cast<size_t>(i)] == "link3.my") my = i;
  ASSERT_GE(my, 0);
  EXPECT_NEAR(l3.m, run.fit.theta[my] / 0.03, 0.05 * l3.m);
  EXPECT_GT(l3.m, 10.0);  // against the truth's 4.8 kg: the box, not the log, decides the split
  EXPECT_LT(run.consistent.torque_difference_pct, 1.0);
  const io::Json j = pipeline::arm_fit_json(run);
  EXPECT_EQ(j["consistent_parameters"]["links"][2]["com_box_m"]["max"][1].get<double>(), 0.03);
  EXPECT_FALSE(j["consistent_parameters"]["links"][1].contains("com_box_m"));
}

TEST(ArmComBox, BadBoxesAreErrorsAtTheirLine) {
  const std::string unknown = puma_with("box_unknown.yaml", "  identify:\n    com_box_m:\n      link4: {min: [0, 0, 0], max: [1, 1, 1]}\n");
  try {
    fit(unknown);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find(unknown + ":" + std::to_string(line_of(unknown, "link4:"))), std::string::npos) << w;
    EXPECT_NE(w.find("links: link1, link2, link3"), std::string::npos) << w;
  }
  const std::string empty = puma_with("box_empty.yaml", "  identify:\n    com_box_m:\n      link2: {min: [0, 0.1, 0], max: [1, 0.1, 1]}\n");
  try {
    fit(empty);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find(empty + ":" + std::to_string(line_of(empty, "link2:"))), std::string::npos) << w;
    EXPECT_NE(w.find("axis y"), std::string::npos) << w;
  }
}
