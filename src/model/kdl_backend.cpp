// jointdyn/model/kdl_backend.cpp: the only Orocos KDL code. ArmModel -> KDL::Chain the way
// kdl_parser's treeFromUrdf builds one (joint origin and axis in the parent frame, segment tip at
// the joint origin, inertia about the CoM in the child link frame), held once by the model; each
// Data holds its own ChainDynParam and ChainIdSolver_RNE (both keep mutable buffers) and JntArrays,
// so no call allocates once the outputs are sized.
#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/jntspaceinertiamatrix.hpp>

#include <cassert>
#include <stdexcept>

#include "model/arm_dynamics.hpp"

namespace jointdyn::model {

namespace {
KDL::Vector to_kdl(const Eigen::Vector3d& v) { return KDL::Vector(v.x(), v.y(), v.z()); }
KDL::Rotation to_kdl(const Eigen::Matrix3d& R) {
  return KDL::Rotation(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2));
}

KDL::Chain chain_of(const ArmModel& arm) {
  KDL::Chain chain;
  for (const ArmSegment& s : arm.segments) {
    const KDL::Frame origin(to_kdl(s.origin_rotation), to_kdl(s.origin_m));
    const KDL::Joint joint = s.fixed ? KDL::Joint(s.joint_name, KDL::Joint::None)
                                     : KDL::Joint(s.joint_name, origin.p, origin.M * to_kdl(s.axis.normalized()),
                                                  KDL::Joint::RotAxis);
    const Eigen::Matrix3d& I = s.inertia_kg_m2;
    const KDL::RotationalInertia Ic(I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2));
    chain.addSegment(KDL::Segment(s.link_name, joint, origin, KDL::RigidBodyInertia(s.mass_kg, to_kdl(s.com_m), Ic)));
  }
  return chain;
}
}  // namespace

struct ArmDynamicsModel::Chain {
  KDL::Chain chain;
  KDL::Vector gravity;
};

struct ArmDynamicsData::Solvers {
  std::shared_ptr<const ArmDynamicsModel::Chain> chain;  // keeps the chain the solvers refer to alive
  KDL::ChainDynParam dyn;       // CRBA for M, RNE without gravity for C q', RNE for g
  KDL::ChainIdSolver_RNE rne;   // with gravity: inverse dynamics, and C q' + g at q'' = 0
  KDL::JntArray q, qd, qdd, zero, out;
  KDL::JntSpaceInertiaMatrix H;
  KDL::Wrenches f_ext;
  // mass_matrix_and_bias: per segment its pose, motion subspace, velocity, acceleration, force and
  // composite inertia (one kinematics pass for both recursions).
  std::vector<KDL::Frame> X;
  std::vector<KDL::Twist> S, v, a;
  std::vector<KDL::Wrench> f;
  std::vector<KDL::RigidBodyInertia> Ic;

  explicit Solvers(std::shared_ptr<const ArmDynamicsModel::Chain> c)
      : chain(std::move(c)),
        dyn(chain->chain, chain->gravity),
        rne(chain->chain, chain->gravity),
        q(chain->chain.getNrOfJoints()),
        qd(chain->chain.getNrOfJoints()),
        qdd(chain->chain.getNrOfJoints()),
        zero(chain->chain.getNrOfJoints()),
        out(chain->chain.getNrOfJoints()),
        H(chain->chain.getNrOfJoints()),
        f_ext(chain->chain.getNrOfSegments(), KDL::Wrench::Zero()),
        X(chain->chain.getNrOfSegments()),
        S(chain->chain.getNrOfSegments()),
        v(chain->chain.getNrOfSegments()),
        a(chain->chain.getNrOfSegments()),
        f(chain->chain.getNrOfSegments()),
        Ic(chain->chain.getNrOfSegments()) {
    KDL::SetToZero(zero);
  }
};

ArmDynamicsModel::ArmDynamicsModel(const ArmModel& arm) : arm_(std::make_shared<const ArmModel>(arm)) {
  auto c = std::make_shared<Chain>();
  c->chain = chain_of(arm);
  c->gravity = to_kdl(arm.gravity_m_s2);
  chain_ = std::move(c);
  const int n = static_cast<int>(chain_->chain.getNrOfJoints());
  assert(static_cast<int>(arm.motors.size()) == n && "one motor per moving joint");
  armature_ = Eigen::VectorXd::Zero(n);
  for (int k = 0; k < n && k < static_cast<int>(arm.motors.size()); ++k)
    armature_[k] = model::armature_kg_m2(arm.motors[static_cast<size_t>(k)]);
}

ArmDynamicsData::ArmDynamicsData(const ArmDynamicsModel& model)
    : kdl(std::make_unique<Solvers>(model.chain())),
      M(model.dof(), model.dof()),
      b(model.dof()),
      llt(model.dof()) {}

ArmDynamicsData::~ArmDynamicsData() = default;

void mass_matrix(const ArmDynamicsModel& model, ArmDynamicsData& data, const Eigen::VectorXd& q, Eigen::MatrixXd& M,
                 bool with_armature) {
  assert(q.size() == model.dof());
  ArmDynamicsData::Solvers& k = *data.kdl;
  k.q.data = q;
  k.dyn.JntToMass(k.q, k.H);
  M = k.H.data;
  if (with_armature) M.diagonal() += model.armature_kg_m2();
}

void bias_forces(const ArmDynamicsModel& model, ArmDynamicsData& data, const Eigen::VectorXd& q,
                 const Eigen::VectorXd& qd, Eigen::VectorXd& b) {
  assert(q.size() == model.dof() && qd.size() == model.dof());
  (void)model;
  ArmDynamicsData::Solvers& k = *data.kdl;
  k.q.data = q;
  k.qd.data = qd;
  if (k.rne.CartToJnt(k.q, k.qd, k.zero, k.f_ext, k.out) < 0)
    throw std::runtime_error("KDL ChainIdSolver_RNE failed");  // sizes are ours: cannot happen
  b = k.out.data;
}

void mass_matrix_and_bias(const ArmDynamicsModel& model, ArmDynamicsData& data, const Eigen::VectorXd& q,
                          const Eigen::VectorXd& qd, Eigen::MatrixXd& M, Eigen::VectorXd& b, bool with_armature) {
  const int n = model.dof();
  assert(q.size() == n && qd.size() == n);
  ArmDynamicsData::Solvers& k = *data.kdl;
  const KDL::Chain& chain = k.chain->chain;
  const int ns = static_cast<int>(chain.getNrOfSegments());
  const KDL::Twist ag = -KDL::Twist(k.chain->gravity, KDL::Vector::Zero());
  M.resize(n, n);
  b.resize(n);
  // Root to tip: the kinematics once, the RNE velocities, accelerations (q'' = 0) and forces
  // (as KDL's ChainIdSolver_RNE), and each link's own inertia as its composite's start.
  for (int i = 0, j = 0; i < ns; ++i) {
    const KDL::Segment& seg = chain.getSegment(static_cast<unsigned>(i));
    const bool moves = seg.getJoint().getType() != KDL::Joint::None;
    const double qi = moves ? q[j] : 0.0, qdi = moves ? qd[j] : 0.0;
    j += moves;
    k.X[i] = seg.pose(qi);
    k.S[i] = k.X[i].M.Inverse(seg.twist(qi, 1.0));
    const KDL::Twist vj = k.S[i] * qdi;
    k.v[i] = i == 0 ? vj : k.X[i].Inverse(k.v[i - 1]) + vj;
    k.a[i] = (i == 0 ? k.X[i].Inverse(ag) : k.X[i].Inverse(k.a[i - 1])) + k.v[i] * vj;
    const KDL::RigidBodyInertia& Ii = seg.getInertia();
    k.f[i] = Ii * k.a[i] + k.v[i] * (Ii * k.v[i]);
    k.Ic[i] = Ii;
  }
  // Tip to root: bias torques and forces passed inwards; composite inertias and M's columns
  // (composite rigid body, as KDL's ChainDynParam::JntToMass).
  for (int i = ns - 1, c = n - 1; i >= 0; --i) {
    const bool moves = chain.getSegment(static_cast<unsigned>(i)).getJoint().getType() != KDL::Joint::None;
    if (i > 0) {
      k.f[i - 1] = k.f[i - 1] + k.X[i] * k.f[i];
      k.Ic[i - 1] = k.Ic[i - 1] + k.X[i] * k.Ic[i];
    }
    if (!moves) continue;
    b[c] = KDL::dot(k.S[i], k.f[i]);
    KDL::Wrench F = k.Ic[i] * k.S[i];
    M(c, c) = KDL::dot(k.S[i], F);
    for (int l = i, r = c; l > 0;) {
      F = k.X[l] * F;
      --l;
      if (chain.getSegment(static_cast<unsigned>(l)).getJoint().getType() == KDL::Joint::None) continue;
      --r;
      M(c, r) = M(r, c) = KDL::dot(F, k.S[l]);
    }
    --c;
  }
  if (with_armature) M.diagonal() += model.armature_kg_m2();
}

void coriolis(const ArmDynamicsModel& model, ArmDynamicsData& data, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
              Eigen::VectorXd& c) {
  assert(q.size() == model.dof() && qd.size() == model.dof());
  (void)model;
  ArmDynamicsData::Solvers& k = *data.kdl;
  k.q.data = q;
  k.qd.data = qd;
  k.dyn.JntToCoriolis(k.q, k.qd, k.out);
  c = k.out.data;
}

void gravity(const ArmDynamicsModel& model, ArmDynamicsData& data, const Eigen::VectorXd& q, Eigen::VectorXd& g) {
  assert(q.size() == model.dof());
  (void)model;
  ArmDynamicsData::Solvers& k = *data.kdl;
  k.q.data = q;
  k.dyn.JntToGravity(k.q, k.out);
  g = k.out.data;
}

void inverse_dynamics(const ArmDynamicsModel& model, ArmDynamicsData& data, const Eigen::VectorXd& q,
                      const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd, Eigen::VectorXd& tau, bool with_armature) {
  assert(q.size() == model.dof() && qd.size() == model.dof() && qdd.size() == model.dof());
  ArmDynamicsData::Solvers& k = *data.kdl;
  k.q.data = q;
  k.qd.data = qd;
  k.qdd.data = qdd;
  if (k.rne.CartToJnt(k.q, k.qd, k.qdd, k.f_ext, k.out) < 0)
    throw std::runtime_error("KDL ChainIdSolver_RNE failed");  // sizes are ours: cannot happen
  tau = k.out.data;
  if (with_armature) tau += model.armature_kg_m2().cwiseProduct(qdd);
}

void forward_dynamics(const ArmDynamicsModel& model, ArmDynamicsData& data, const Eigen::VectorXd& q,
                      const Eigen::VectorXd& qd, const Eigen::VectorXd& tau, Eigen::VectorXd& qdd, bool with_armature) {
  mass_matrix_and_bias(model, data, q, qd, data.M, data.b, false);
  data.b = tau - data.b;
  static const Eigen::VectorXd kNone;
  solve_forward_dynamics(data.M, with_armature ? model.armature_kg_m2() : kNone, data.b, data.llt, qdd);
}

// ArmDynamics: the model shared, a Data lent per call.

class ArmDynamics::Lease {
 public:
  explicit Lease(const ArmDynamics& d) : owner_(d) {
    {
      const std::lock_guard<std::mutex> lock(d.mutex_);
      if (!d.pool_.empty()) {
        data_ = std::move(d.pool_.back());
        d.pool_.pop_back();
      }
    }
    if (!data_) data_ = std::make_unique<ArmDynamicsData>(*d.model_);
  }
  ~Lease() {
    const std::lock_guard<std::mutex> lock(owner_.mutex_);
    owner_.pool_.push_back(std::move(data_));
  }
  Lease(const Lease&) = delete;
  Lease& operator=(const Lease&) = delete;
  ArmDynamicsData& operator*() { return *data_; }

 private:
  const ArmDynamics& owner_;
  std::unique_ptr<ArmDynamicsData> data_;
};

ArmDynamics::ArmDynamics(const ArmModel& arm) : model_(std::make_shared<const ArmDynamicsModel>(arm)) {}
ArmDynamics::ArmDynamics(std::shared_ptr<const ArmDynamicsModel> model) : model_(std::move(model)) {}

ArmDynamics& ArmDynamics::operator=(const ArmDynamics& o) {
  if (this != &o) {
    const std::lock_guard<std::mutex> lock(mutex_);
    model_ = o.model_;
    pool_.clear();  // Data built for the old model
  }
  return *this;
}

ArmDynamics::~ArmDynamics() = default;

void ArmDynamics::mass_matrix(const Eigen::VectorXd& q, Eigen::MatrixXd& M) const {
  Lease d(*this);
  model::mass_matrix(*model_, *d, q, M, false);
}

void ArmDynamics::coriolis(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, Eigen::VectorXd& c) const {
  Lease d(*this);
  model::coriolis(*model_, *d, q, qd, c);
}

void ArmDynamics::gravity(const Eigen::VectorXd& q, Eigen::VectorXd& g) const {
  Lease d(*this);
  model::gravity(*model_, *d, q, g);
}

void ArmDynamics::bias_forces(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, Eigen::VectorXd& b) const {
  Lease d(*this);
  model::bias_forces(*model_, *d, q, qd, b);
}

void ArmDynamics::mass_matrix_and_bias(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, Eigen::MatrixXd& M,
                                       Eigen::VectorXd& b) const {
  Lease d(*this);
  model::mass_matrix_and_bias(*model_, *d, q, qd, M, b, false);
}

void ArmDynamics::mass_matrix_with_rotors(const Eigen::VectorXd& q, Eigen::MatrixXd& M) const {
  Lease d(*this);
  model::mass_matrix(*model_, *d, q, M, true);
}

void ArmDynamics::inverse_dynamics(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd,
                                   Eigen::VectorXd& tau, bool with_rotors) const {
  Lease d(*this);
  model::inverse_dynamics(*model_, *d, q, qd, qdd, tau, with_rotors);
}

void ArmDynamics::forward_dynamics(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& tau,
                                   Eigen::VectorXd& qdd, bool with_rotors) const {
  Lease d(*this);
  model::forward_dynamics(*model_, *d, q, qd, tau, qdd, with_rotors);
}

}  // namespace jointdyn::model
