// The published UR5 and Panda URDFs (../shared/data/arms/, through configs/ur5.yaml and
// configs/panda.yaml) load, and their dynamics at seeded states agree with a second computation:
// M's columns from recursive Newton-Euler with unit accelerations, C q' from the Christoffel
// symbols of finite differences of M, g as the gradient of the potential energy (forward
// kinematics written here from the URDF frames, not KDL's), inverse dynamics as M q'' + C q' + g.
// Skipped when the shared folder is not beside the checkout.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <fstream>
#include <random>

#include "io/config/arm_config.hpp"
#include "model/arm_dynamics.hpp"

namespace jointdyn {
namespace {

bool shared_arms_present() {
  return std::ifstream(JOINTDYN_SOURCE_DIR "/../shared/data/arms/ur5_robot.urdf").good() &&
         std::ifstream(JOINTDYN_SOURCE_DIR "/../shared/data/arms/panda.urdf").good();
}

// Potential energy V(q) = -sum m g . p_com (the frames of model/arm_model.hpp, written out here).
double potential_energy(const model::ArmModel& arm, const Eigen::VectorXd& q) {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  double V = 0.0;
  int k = 0;
  for (const model::ArmSegment& s : arm.segments) {
    p = p + R * s.origin_m;
    R = R * s.origin_rotation;
    if (!s.fixed) R = R * Eigen::AngleAxisd(q[k++], s.axis.normalized()).toRotationMatrix();
    V -= s.mass_kg * arm.gravity_m_s2.dot(p + R * s.com_m);
  }
  return V;
}

// d f / d q_k by the five-point stencil (error h^4 f^(5) / 30).
// (The result is evaluated into f's own type: an Eigen expression would outlive its operands.)
template <typename F>
auto derivative(const F& f, Eigen::VectorXd q, int k, double h = 1e-3) -> std::decay_t<decltype(f(q))> {
  const double q0 = q[k];
  auto at = [&](double d) {
    q[k] = q0 + d;
    return f(q);
  };
  const auto p1 = at(h), m1 = at(-h), p2 = at(2 * h), m2 = at(-2 * h);
  return ((p1 - m1) * 8.0 - (p2 - m2)) / (12.0 * h);
}

double scale_of(const Eigen::MatrixXd& m) { return 1.0 + m.cwiseAbs().maxCoeff(); }

void check_dynamics(const std::string& config, int joints) {
  const io::ArmConfig cfg = io::load_arm_config(JOINTDYN_SOURCE_DIR "/" + config);
  const int n = cfg.arm.dof();
  ASSERT_EQ(n, joints) << config;
  const model::ArmDynamicsModel model(cfg.arm);
  model::ArmDynamicsData data(model);
  std::mt19937 rng(20261224);
  std::uniform_real_distribution<double> angle(-3.0, 3.0), speed(-2.0, 2.0);
  for (int sample = 0; sample < 8; ++sample) {
    Eigen::VectorXd q(n), qd(n), qdd(n);
    for (int k = 0; k < n; ++k) q[k] = angle(rng), qd[k] = speed(rng), qdd[k] = speed(rng);
    Eigen::MatrixXd M;
    Eigen::VectorXd c, g, b, tau, zero = Eigen::VectorXd::Zero(n);
    model::mass_matrix(model, data, q, M);
    model::coriolis(model, data, q, qd, c);
    model::gravity(model, data, q, g);
    model::bias_forces(model, data, q, qd, b);
    const std::string at = config + " sample " + std::to_string(sample);
    // M: column j = ID(q, 0, e_j) - ID(q, 0, 0), links only.
    Eigen::VectorXd g_id;
    model::inverse_dynamics(model, data, q, zero, zero, g_id, false);
    for (int j = 0; j < n; ++j) {
      Eigen::VectorXd e = Eigen::VectorXd::Unit(n, j), col;
      model::inverse_dynamics(model, data, q, zero, e, col, false);
      EXPECT_LT((col - g_id - M.col(j)).cwiseAbs().maxCoeff(), 1e-9 * scale_of(M)) << at << " column " << j;
    }
    EXPECT_LT((M - M.transpose()).cwiseAbs().maxCoeff(), 1e-12 * scale_of(M)) << at;
    // C q' from the Christoffel symbols: c_i = sum_jk (dM_ij/dq_k - 1/2 dM_jk/dq_i) qd_j qd_k.
    auto mass = [&](const Eigen::VectorXd& x) {
      Eigen::MatrixXd m;
      model::mass_matrix(model, data, x, m);
      return m;
    };
    std::vector<Eigen::MatrixXd> dM(static_cast<size_t>(n));
    for (int k = 0; k < n; ++k) dM[static_cast<size_t>(k)] = derivative(mass, q, k);
    Eigen::VectorXd c_ref = Eigen::VectorXd::Zero(n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int k = 0; k < n; ++k)
          c_ref[i] += (dM[static_cast<size_t>(k)](i, j) - 0.5 * dM[static_cast<size_t>(i)](j, k)) * qd[j] * qd[k];
    EXPECT_LT((c - c_ref).cwiseAbs().maxCoeff(), 1e-9 * scale_of(c_ref)) << at << "\n" << c.transpose() << "\n" << c_ref.transpose();
    // g = dV/dq.
    Eigen::VectorXd g_ref(n);
    for (int k = 0; k < n; ++k) g_ref[k] = derivative([&](const Eigen::VectorXd& x) { return potential_energy(cfg.arm, x); }, q, k);
    EXPECT_LT((g - g_ref).cwiseAbs().maxCoeff(), 1e-9 * scale_of(g_ref)) << at << "\n" << g.transpose() << "\n" << g_ref.transpose();
    EXPECT_LT((g_id - g).cwiseAbs().maxCoeff(), 1e-12 * scale_of(g)) << at;
    // The fused pass (our recursions over KDL's frames) against KDL's two solvers.
    Eigen::MatrixXd Mf;
    Eigen::VectorXd bf;
    model::mass_matrix_and_bias(model, data, q, qd, Mf, bf);
    EXPECT_LT((Mf - M).cwiseAbs().maxCoeff(), 1e-12 * scale_of(M)) << at;
    EXPECT_LT((bf - b).cwiseAbs().maxCoeff(), 1e-12 * scale_of(b)) << at;
    // One pass for C q' + g; inverse dynamics with the armature = (M + diag(a)) q'' + C q' + g.
    EXPECT_LT((b - c - g).cwiseAbs().maxCoeff(), 1e-12 * scale_of(b)) << at;
    model::inverse_dynamics(model, data, q, qd, qdd, tau, true);
    const Eigen::VectorXd want = (M + Eigen::MatrixXd(model.armature_kg_m2().asDiagonal())) * qdd + c + g;
    EXPECT_LT((tau - want).cwiseAbs().maxCoeff(), 1e-9 * scale_of(want)) << at;
    Eigen::VectorXd back;
    model::forward_dynamics(model, data, q, qd, tau, back, true);
    EXPECT_LT((back - qdd).cwiseAbs().maxCoeff(), 1e-9 * scale_of(qdd)) << at;
  }
}

TEST(ArmPublished, Ur5AndPandaLoadAndTheirDynamicsAgreeWithASecondComputation) {
  if (!shared_arms_present()) GTEST_SKIP() << "../shared/data/arms/ is not beside this checkout";
  check_dynamics("configs/ur5.yaml", 6);
  check_dynamics("configs/panda.yaml", 7);
}

TEST(ArmPublished, ArmatureIsNSquaredJmStoredOnceAndTheWrapperIsShared) {
  if (!shared_arms_present()) GTEST_SKIP() << "../shared/data/arms/ is not beside this checkout";
  const io::ArmConfig cfg = io::load_arm_config(JOINTDYN_SOURCE_DIR "/configs/ur5.yaml");
  const model::ArmDynamics dyn(cfg.arm);
  EXPECT_NEAR(dyn.rotor_inertia_kg_m2()[0], 101.0 * 101.0 * 0.4e-4, 1e-15);
  EXPECT_NEAR(dyn.rotor_inertia_kg_m2()[5], 101.0 * 101.0 * 0.1e-4, 1e-15);
  const model::ArmDynamics copy(dyn);  // shares the model
  EXPECT_EQ(copy.model().get(), dyn.model().get());
}

}  // namespace
}  // namespace jointdyn
