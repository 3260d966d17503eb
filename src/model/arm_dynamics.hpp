// jointdyn/model/arm_dynamics.hpp: the rigid-body dynamics of a model::ArmModel,
//   tau = M(q) q'' + C(q, q') q' + g(q) + diag(a) q''      (link side, SI)
// in Pinocchio's shape: an immutable ArmDynamicsModel built once (the chain and the armature
// a = n^2 Jm per joint, the rotor spinning n times faster than its link, stored once here), an
// ArmDynamicsData of work buffers (one per thread), and the algorithms as free functions over
// (model, data, ...). Orocos KDL underneath (ChainDynParam's composite-rigid-body M,
// ChainIdSolver_RNE for inverse dynamics and for C q' + g in one pass); KDL lives only in
// model/kdl_backend.cpp.
//
// Threads: one ArmDynamicsModel serves any number of threads; each thread needs its own
// ArmDynamicsData. ArmDynamics (the RigidBodyDynamics the simulation and the workspace take)
// wraps a shared model and lends each call a Data from a small pool, so it too may be shared.
#pragma once
#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <memory>
#include <mutex>
#include <vector>

#include "model/arm_model.hpp"
#include "model/rigid_body.hpp"

namespace jointdyn::model {

//! The immutable model: the chain (KDL) and the armature. Cheap to share (copies share the chain).
class ArmDynamicsModel {
 public:
  explicit ArmDynamicsModel(const ArmModel& arm);
  //! Number of moving joints.
  int dof() const { return static_cast<int>(armature_.size()); }
  //! Armature a_i = armature_kg_m2(motor i) = n^2 Jm (link side) [kg m^2], from the ArmModel's motors.
  const Eigen::VectorXd& armature_kg_m2() const { return armature_; }
  const ArmModel& arm() const { return *arm_; }

  struct Chain;  // the KDL chain and gravity (kdl_backend.cpp)
  const std::shared_ptr<const Chain>& chain() const { return chain_; }

 private:
  std::shared_ptr<const ArmModel> arm_;
  std::shared_ptr<const Chain> chain_;
  Eigen::VectorXd armature_;
};

//! Work buffers and KDL solvers for one thread. Built from a model; valid with that model only.
class ArmDynamicsData {
 public:
  explicit ArmDynamicsData(const ArmDynamicsModel& model);
  ~ArmDynamicsData();
  ArmDynamicsData(const ArmDynamicsData&) = delete;
  ArmDynamicsData& operator=(const ArmDynamicsData&) = delete;

  struct Solvers;  // kdl_backend.cpp
  std::unique_ptr<Solvers> kdl;
  Eigen::MatrixXd M;  //!< the last mass matrix (forward_dynamics)
  Eigen::VectorXd b;  //!< the last bias forces (forward_dynamics)
  Eigen::LLT<Eigen::MatrixXd> llt;
};

//! M(q) [kg m^2] (composite rigid body); plus diag(armature) when with_armature.
void mass_matrix(const ArmDynamicsModel& model, ArmDynamicsData& data, const Eigen::VectorXd& q, Eigen::MatrixXd& M,
                 bool with_armature = false);
//! C(q, q') q' + g(q) [N m], one recursive Newton-Euler pass at q'' = 0.
void bias_forces(const ArmDynamicsModel& model, ArmDynamicsData& data, const Eigen::VectorXd& q,
                 const Eigen::VectorXd& qd, Eigen::VectorXd& b);
//! M(q) and C(q, q') q' + g(q) together, the kinematics computed once for both recursions (the
//! composite rigid body for M, Newton-Euler at q'' = 0 for the bias); as mass_matrix() and
//! bias_forces() to rounding, faster than the two calls.
void mass_matrix_and_bias(const ArmDynamicsModel& model, ArmDynamicsData& data, const Eigen::VectorXd& q,
                          const Eigen::VectorXd& qd, Eigen::MatrixXd& M, Eigen::VectorXd& b, bool with_armature = false);
//! C(q, q') q' [N m] (the pass without gravity).
void coriolis(const ArmDynamicsModel& model, ArmDynamicsData& data, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
              Eigen::VectorXd& c);
//! g(q) [N m], the torque that holds the arm still against ArmModel::gravity_m_s2.
void gravity(const ArmDynamicsModel& model, ArmDynamicsData& data, const Eigen::VectorXd& q, Eigen::VectorXd& g);
//! tau = M q'' + C q' + g [N m] by recursive Newton-Euler, plus diag(armature) q'' when with_armature.
void inverse_dynamics(const ArmDynamicsModel& model, ArmDynamicsData& data, const Eigen::VectorXd& q,
                      const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd, Eigen::VectorXd& tau,
                      bool with_armature = true);
//! q'' = (M + diag(armature))^-1 (tau - C q' - g) [rad/s^2] (no armature unless with_armature),
//! through solve_forward_dynamics() (rigid_body.hpp), the one forward-dynamics solve.
void forward_dynamics(const ArmDynamicsModel& model, ArmDynamicsData& data, const Eigen::VectorXd& q,
                      const Eigen::VectorXd& qd, const Eigen::VectorXd& tau, Eigen::VectorXd& qdd,
                      bool with_armature = true);

//! The RigidBodyDynamics of an ArmModel: a shared ArmDynamicsModel plus a pool of Data, one lent
//! to each call (so const calls from several threads are safe). Copies share the model.
class ArmDynamics : public RigidBodyDynamics {
 public:
  explicit ArmDynamics(const ArmModel& arm);
  explicit ArmDynamics(std::shared_ptr<const ArmDynamicsModel> model);
  ArmDynamics(const ArmDynamics& other) : RigidBodyDynamics(other), model_(other.model_) {}
  ArmDynamics& operator=(const ArmDynamics& other);
  ~ArmDynamics() override;

  int dof() const override { return model_->dof(); }
  //! M(q) [kg m^2], links only.
  void mass_matrix(const Eigen::VectorXd& q, Eigen::MatrixXd& M) const override;
  //! C(q, q') q' [N m].
  void coriolis(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, Eigen::VectorXd& c) const override;
  //! g(q) [N m].
  void gravity(const Eigen::VectorXd& q, Eigen::VectorXd& g) const override;
  //! C(q, q') q' + g(q) [N m] in one pass.
  void bias_forces(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, Eigen::VectorXd& b) const override;
  //! M(q) and C(q, q') q' + g(q) in one pass (model::mass_matrix_and_bias).
  void mass_matrix_and_bias(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, Eigen::MatrixXd& M,
                            Eigen::VectorXd& b) const override;

  //! The armature n^2 Jm per joint [kg m^2] (link side).
  const Eigen::VectorXd& rotor_inertia_kg_m2() const { return model_->armature_kg_m2(); }
  //! M(q) + diag(n^2 Jm) [kg m^2].
  void mass_matrix_with_rotors(const Eigen::VectorXd& q, Eigen::MatrixXd& M) const;
  //! model::inverse_dynamics() with this object's model.
  void inverse_dynamics(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd,
                        Eigen::VectorXd& tau, bool with_rotors = true) const;
  //! model::forward_dynamics() with this object's model.
  void forward_dynamics(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& tau,
                        Eigen::VectorXd& qdd, bool with_rotors = true) const;

  const ArmModel& arm() const { return model_->arm(); }
  const std::shared_ptr<const ArmDynamicsModel>& model() const { return model_; }

 private:
  class Lease;  // a Data borrowed from the pool for one call
  std::shared_ptr<const ArmDynamicsModel> model_;
  mutable std::mutex mutex_;
  mutable std::vector<std::unique_ptr<ArmDynamicsData>> pool_;
};

}  // namespace jointdyn::model
