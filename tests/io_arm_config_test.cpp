// Rigid-body arm configs (io/config/arm_config.hpp): the URDF and DH descriptions of one arm give the
// same dynamics; the rigid paper arm is the rod model of configs/paper_arm.yaml; published but
// inconsistent inertias warn; bad URDFs and configs name the file and the element.
#include <gtest/gtest.h>

#include <fstream>
#include <random>

#include "cli_util.hpp"
#include "core/error.hpp"
#include "io/config/arm_config.hpp"
#include "io/config/model_config.hpp"
#include "model/arm_dynamics.hpp"

using namespace jointdyn;
using test::write_temp;

namespace {
std::string cfg(const std::string& name) { return test::source_dir() + "/configs/" + name; }

// Largest difference of M, C q', g between two arms over seeded random states.
double max_difference(const model::ArmDynamics& a, const model::ArmDynamics& b) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  double worst = 0.0;
  for (int i = 0; i < 30; ++i) {
    Eigen::VectorXd q(a.dof()), qd(a.dof());
    for (int k = 0; k < a.dof(); ++k) q[k] = u(rng), qd[k] = u(rng);
    Eigen::MatrixXd Ma, Mb;
    Eigen::VectorXd ca, cb, ga, gb;
    a.mass_matrix_with_rotors(q, Ma);
    b.mass_matrix_with_rotors(q, Mb);
    a.coriolis(q, qd, ca);
    b.coriolis(q, qd, cb);
    a.gravity(q, ga);
    b.gravity(q, gb);
    worst = std::max({worst, (Ma - Mb).cwiseAbs().maxCoeff(), (ca - cb).cwiseAbs().maxCoeff(),
                      (ga - gb).cwiseAbs().maxCoeff()});
  }
  return worst;
}

std::string load_error(const std::string& path) {
  try {
    io::load_arm_config(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

const char* kMotor =
    "{motor_inertia_kg_m2: 1e-4, gear_ratio: 10, resistance_ohm: 1, inductance_H: 1e-3, "
    "torque_constant_Nm_per_A: 0.1, back_emf_V_s_per_rad: 0.1}";

std::string dh_config(const std::string& inertia2, const std::string& joints) {
  return std::string(
             "arm:\n"
             "  dh:\n"
             "    links:\n"
             "      - {joint: j1, link: l1, a_m: 1.0, mass_kg: 1, com_m: [-0.5, 0, 0], inertia_kg_m2: [0, 0.1, 0.1]}\n"
             "      - {joint: j2, link: l2, a_m: 0.5, mass_kg: 1, com_m: [-0.2, 0, 0], inertia_kg_m2: ") +
         inertia2 + "}\n  joints:\n" + joints;
}

std::string urdf_text(const std::string& link2_inertial, const std::string& extra = "") {
  return "<robot name=\"t\">\n<link name=\"base\"/>\n"
         "<joint name=\"j1\" type=\"revolute\"><parent link=\"base\"/><child link=\"l1\"/>"
         "<axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>\n"
         "<link name=\"l1\"><inertial><mass value=\"1\"/><inertia ixx=\"0.1\" iyy=\"0.1\" izz=\"0.1\" ixy=\"0\" "
         "ixz=\"0\" iyz=\"0\"/></inertial></link>\n"
         "<joint name=\"j2\" type=\"continuous\"><parent link=\"l1\"/><child link=\"l2\"/>"
         "<origin xyz=\"1 0 0\"/><axis xyz=\"0 0 1\"/></joint>\n"
         "<link name=\"l2\">" +
         link2_inertial + "</link>\n" + extra + "</robot>\n";
}

std::string urdf_config(const std::string& urdf_path, const std::string& tip = "l2") {
  return "arm:\n  urdf: " + urdf_path + "\n  base_link: base\n  tip_link: " + tip + "\n  joints:\n    j1: " + kMotor +
         "\n    j2: " + kMotor + "\n";
}
const char* kGoodInertial =
    "<inertial><mass value=\"1\"/><inertia ixx=\"0.1\" iyy=\"0.1\" izz=\"0.1\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>";
}  // namespace

TEST(ArmConfig, UrdfAndDhDescriptionsAgree) {
  for (const auto& pair : {std::make_pair("puma560.yaml", "puma560_urdf.yaml"),
                           std::make_pair("paper_arm_dh.yaml", "paper_arm_urdf.yaml")}) {
    const auto dh = io::load_arm_config(cfg(pair.first));
    const auto urdf = io::load_arm_config(cfg(pair.second));
    ASSERT_EQ(dh.arm.dof(), 3);
    ASSERT_EQ(urdf.arm.dof(), 3);
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(dh.arm.moving()[k]->joint_name, urdf.arm.moving()[k]->joint_name);
      EXPECT_NEAR(dh.arm.moving()[k]->min_rad, urdf.arm.moving()[k]->min_rad, 1e-15);
      EXPECT_NEAR(dh.arm.moving()[k]->max_rad, urdf.arm.moving()[k]->max_rad, 1e-15);
    }
    EXPECT_LT(max_difference(model::ArmDynamics(dh.arm), model::ArmDynamics(urdf.arm)), 1e-12) << pair.first;
  }
}

TEST(ArmConfig, PumaLoadsWithWarningsNamingLinksOneAndThree) {
  const auto c = io::load_arm_config(cfg("puma560.yaml"));
  ASSERT_EQ(c.warnings.size(), 2u);
  EXPECT_NE(c.warnings[0].find("link 'link1'"), std::string::npos) << c.warnings[0];
  EXPECT_NE(c.warnings[0].find("semi-definite"), std::string::npos) << c.warnings[0];
  EXPECT_NE(c.warnings[0].find("puma560.yaml:"), std::string::npos) << c.warnings[0];
  EXPECT_NE(c.warnings[1].find("link 'link3'"), std::string::npos) << c.warnings[1];
  EXPECT_NE(c.warnings[1].find("triangle"), std::string::npos) << c.warnings[1];
  const auto u = io::load_arm_config(cfg("puma560_urdf.yaml"));
  EXPECT_EQ(u.warnings.size(), 2u);
  EXPECT_DOUBLE_EQ(c.arm.motors[1].gear_ratio, 107.815);
  EXPECT_DOUBLE_EQ(c.arm.motors[2].motor_inertia_kg_m2, 200e-6);
}

// The rigid paper arm is the rod model of configs/paper_arm.yaml: same M_ii at every pose.
TEST(ArmConfig, RigidPaperArmIsTheRodModel) {
  const auto rigid = io::load_arm_config(cfg("paper_arm_dh.yaml"));
  EXPECT_TRUE(rigid.warnings.empty());
  const auto rods = io::load_model_config(cfg("paper_arm.yaml"));
  ASSERT_TRUE(rods.arm.has_value());
  const model::ArmDynamics dyn(rigid.arm);
  for (double q1 : {-1.2, 0.0, 0.4})
    for (double q2 : {-2.0, 0.0, 0.9}) {
      Eigen::MatrixXd M;
      dyn.mass_matrix(Eigen::Vector3d(0.3, q1, q2), M);
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(M(k, k), model::link_inertia_kg_m2(*rods.arm, k, q1, q2), 1e-12);
    }
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(rigid.arm.motors[k].motor_inertia_kg_m2, rods.joints[k].motor_inertia_kg_m2);
    EXPECT_EQ(rigid.arm.motors[k].resistance_ohm, rods.joints[k].resistance_ohm);
  }
}

TEST(ArmConfig, BadDhConfigsNameFileLineAndElement) {
  const std::string motors = std::string("    j1: ") + kMotor + "\n    j2: " + kMotor + "\n";
  std::string path = write_temp("arm.yaml", dh_config("[0.1, -0.2, 0.1]", motors));
  std::string e = load_error(path);
  EXPECT_NE(e.find(path + ":5:"), std::string::npos) << e;
  EXPECT_NE(e.find("link 'l2'"), std::string::npos) << e;
  EXPECT_NE(e.find("negative eigenvalue"), std::string::npos) << e;

  e = load_error(write_temp("arm.yaml", dh_config("[0.1, .nan, 0.1]", motors)));
  EXPECT_NE(e.find("link 'l2'"), std::string::npos) << e;
  EXPECT_NE(e.find("NaN"), std::string::npos) << e;

  path = write_temp("arm.yaml", dh_config("[0.1, 0.1, 0.1]", motors + "    j3: " + kMotor + "\n"));
  e = load_error(path);
  EXPECT_NE(e.find(path + ":9:"), std::string::npos) << e;
  EXPECT_NE(e.find("'arm.joints.j3': no such joint"), std::string::npos) << e;

  e = load_error(write_temp("arm.yaml", dh_config("[0.1, 0.1, 0.1]", "    {}\n")));
  EXPECT_NE(e.find("no joint has motor data"), std::string::npos) << e;
  e = load_error(write_temp("arm.yaml", dh_config("[0.1, 0.1, 0.1]", std::string("    j2: ") + kMotor +
                                                                        "\n  hold_rad: {j2: 0.5}\n")));
  EXPECT_NE(e.find("'arm.hold_rad.j2': the joint has motor data"), std::string::npos) << e;

  e = load_error(cfg("paper_arm.yaml"));
  EXPECT_NE(e.find("paper_arm.yaml:9:"), std::string::npos) << e;  // the links map
  EXPECT_NE(e.find("convert"), std::string::npos) << e;
}

TEST(ArmConfig, BadUrdfsNameFileAndElement) {
  std::string urdf = write_temp("arm.urdf", urdf_text(kGoodInertial));
  EXPECT_EQ(load_error(write_temp("arm.yaml", urdf_config(urdf))), "");

  std::string e = load_error(write_temp("arm.yaml", urdf_config(urdf, "l9")));
  EXPECT_NE(e.find(urdf + ": no link named 'l9'"), std::string::npos) << e;

  // l2 -> l1 closes a loop: l1 is the child of j1 and of j3.
  urdf = write_temp("arm.urdf", urdf_text(kGoodInertial,
                                          "<joint name=\"j3\" type=\"fixed\"><parent link=\"l2\"/><child "
                                          "link=\"l1\"/></joint>\n"));
  e = load_error(write_temp("arm.yaml", urdf_config(urdf)));
  EXPECT_NE(e.find(urdf), std::string::npos) << e;
  EXPECT_NE(e.find("loop"), std::string::npos) << e;

  urdf = write_temp("arm.urdf", urdf_text("<inertial><mass value=\"1\"/><inertia ixx=\"0.1\" iyy=\"0.1\" izz=\"-0.3\" "
                                          "ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>"));
  e = load_error(write_temp("arm.yaml", urdf_config(urdf)));
  EXPECT_NE(e.find(urdf + ": link 'l2'"), std::string::npos) << e;
  EXPECT_NE(e.find("negative eigenvalue"), std::string::npos) << e;

  urdf = write_temp("arm.urdf", urdf_text("<inertial><mass value=\"1\"/><inertia ixx=\"nan\" iyy=\"0.1\" izz=\"0.1\" "
                                          "ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>"));
  e = load_error(write_temp("arm.yaml", urdf_config(urdf)));
  EXPECT_NE(e.find(urdf), std::string::npos) << e;
  EXPECT_NE(e.find("ixx is not a valid double"), std::string::npos) << e;  // urdfdom's words
  EXPECT_NE(e.find("Link [l2]"), std::string::npos) << e;

  urdf = write_temp("arm.urdf", "<robot name=\"t\"><link name=\"base\"/></robot");
  e = load_error(write_temp("arm.yaml", urdf_config(urdf)));
  EXPECT_NE(e.find(urdf + ": not a valid URDF"), std::string::npos) << e;
}

// An inertial's origin rotation is applied: a rod along z turned onto x by pitch = pi/2.
TEST(ArmConfig, UrdfInertialRotationIsHonoured) {
  const std::string along_z =
      "<inertial><origin xyz=\"0.3 0 0\" rpy=\"0 1.5707963267948966 0\"/><mass value=\"2\"/>"
      "<inertia ixx=\"0.04\" iyy=\"0.04\" izz=\"0\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>";
  const std::string urdf = write_temp("arm.urdf", urdf_text(along_z));
  const auto c = io::load_arm_config(write_temp("arm.yaml", urdf_config(urdf)));
  const Eigen::Matrix3d I = c.arm.segments[1].inertia_kg_m2;
  EXPECT_NEAR(I(0, 0), 0.0, 1e-15);
  EXPECT_NEAR(I(1, 1), 0.04, 1e-15);
  EXPECT_NEAR(I(2, 2), 0.04, 1e-15);
  // Joint 2 sees the rod about its axis (z): Izz + m d^2.
  Eigen::MatrixXd M;
  model::ArmDynamics(c.arm).mass_matrix(Eigen::Vector2d(0.0, 0.0), M);
  EXPECT_NEAR(M(1, 1), 0.04 + 2.0 * 0.09, 1e-12);
}

// A joint without motor data is held by its gearbox: a fixed joint of cfg.arm at its angle, so
// the motorised joints' M, C q' and g are the full chain's rows and columns of those joints with
// the held joint at that angle and still (to rounding, at seeded states).
TEST(ArmConfig, JointWithoutMotorDataIsHeldAtItsAngle) {
  const std::string path = write_temp(
      "held.yaml", dh_config("[0.1, 0.1, 0.1]", std::string("    j1: ") + kMotor + "\n  hold_rad: {j2: 0.7}\n"));
  const io::ArmConfig c = io::load_arm_config(path);
  ASSERT_EQ(c.arm.dof(), 1);
  ASSERT_EQ(c.full.dof(), 2);
  ASSERT_EQ(c.held_joints, std::vector<std::string>{"j2"});
  EXPECT_EQ(c.held_rad, std::vector<double>{0.7});
  EXPECT_EQ(c.arm.motors.at(0).name, "j1");
  EXPECT_EQ(c.drives.size(), 1u);

  if (!std::ifstream(test::source_dir() + "/../shared/data/arms/panda.urdf").good())
    GTEST_SKIP() << "../shared/data/arms/ is not beside this checkout";
  const io::ArmConfig p = io::load_arm_config(cfg("panda_shoulder_elbow.yaml"));
  ASSERT_EQ(p.arm.dof(), 2);
  ASSERT_EQ(p.held_joints.size(), 5u);
  EXPECT_EQ(p.held_rad, (std::vector<double>{0.0, 0.0, 0.0, 1.57, 0.78}));
  const model::ArmDynamics held(p.arm), full(p.full);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  double worst = 0.0;
  for (int i = 0; i < 20; ++i) {
    Eigen::VectorXd q(2), qd(2), qf, qdf = Eigen::VectorXd::Zero(7);
    q << u(rng), u(rng);
    qd << u(rng), u(rng);
    qf = io::full_pose(p, q);
    EXPECT_EQ(qf[3], q[1]);
    EXPECT_EQ(qf[5], 1.57);
    qdf[1] = qd[0], qdf[3] = qd[1];
    Eigen::MatrixXd Mh, Mf;
    Eigen::VectorXd bh, bf;
    held.mass_matrix_and_bias(q, qd, Mh, bh);
    full.mass_matrix_and_bias(qf, qdf, Mf, bf);
    const std::vector<int> m = {1, 3};
    for (int r = 0; r < 2; ++r) {
      worst = std::max(worst, std::abs(bh[r] - bf[m[r]]));
      for (int k = 0; k < 2; ++k) worst = std::max(worst, std::abs(Mh(r, k) - Mf(m[r], m[k])));
    }
  }
  EXPECT_LT(worst, 1e-12);

  // A --q of every joint holds the held ones at its values.
  io::ArmConfig h = p;
  const auto qm = io::split_full_pose(&h, {0.1, 0.2, 0.3, -1.0, 0.5, 1.0, 0.4}, "--q");
  EXPECT_EQ(qm, (std::vector<double>{0.2, -1.0}));
  EXPECT_EQ(h.held_rad, (std::vector<double>{0.1, 0.3, 0.5, 1.0, 0.4}));
  EXPECT_THROW(io::hold_at(&h, {0.0}, "--q"), InputError);
}
