// jointdyn/model/arm_regressor.cpp: the Newton-Euler regressor of model/arm_regressor.hpp.
#include "model/arm_regressor.hpp"

#include <Eigen/Geometry>

#include <cassert>
#include <cmath>

#include "model/joint.hpp"

namespace jointdyn::model {
namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return S;
}

// I v = L(v) [Ixx, Ixy, Ixz, Iyy, Iyz, Izz].
Eigen::Matrix<double, 3, 6> inertia_map(const Eigen::Vector3d& v) {
  Eigen::Matrix<double, 3, 6> L;
  L << v.x(), v.y(), v.z(), 0.0, 0.0, 0.0,  //
      0.0, v.x(), 0.0, v.y(), v.z(), 0.0,   //
      0.0, 0.0, v.x(), 0.0, v.y(), v.z();
  return L;
}

// Walk the segments: moving segments become bodies; fixed ones fold into the transform to the
// next moving joint and, when a moving body precedes them, their link into that body. `on_body`
// gets (segment, R0, p0) of each moving segment, `on_link` (body index, 10 parameters in its
// frame) of every link that moves.
template <typename OnBody, typename OnLink>
void walk(const ArmModel& arm, OnBody on_body, OnLink on_link) {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  // last moving frame (or base) -> current frame
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  int body = -1;
  for (const ArmSegment& s : arm.segments) {
    const Eigen::Matrix3d R_seg = R * s.origin_rotation;
    const Eigen::Vector3d p_seg = R * s.origin_m + p;
    if (!s.fixed) {
      ++body;
      on_body(s, R_seg, p_seg);
      on_link(body, link_parameters(s.mass_kg, s.com_m, s.inertia_kg_m2));
      R.setIdentity();
      p.setZero();
      continue;
    }
    R = R_seg;
    p = p_seg;
    if (body >= 0)  // a link fixed to a moving one: its inertials carried into that frame
      on_link(body, link_parameters(s.mass_kg, R * s.com_m + p, R * s.inertia_kg_m2 * R.transpose()));
  }
}

}  // namespace

Eigen::Matrix<double, 10, 1> link_parameters(double m, const Eigen::Vector3d& c, const Eigen::Matrix3d& Ic) {
  const Eigen::Matrix3d Io = Ic + m * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
  Eigen::Matrix<double, 10, 1> p;
  p << m, m * c.x(), m * c.y(), m * c.z(), Io(0, 0), Io(0, 1), Io(0, 2), Io(1, 1), Io(1, 2), Io(2, 2);
  return p;
}

void link_inertials(const Eigen::Matrix<double, 10, 1>& p, double* m, Eigen::Vector3d* c, Eigen::Matrix3d* Ic) {
  *m = p[0];
  *c = p[0] != 0.0 ? Eigen::Vector3d(Eigen::Vector3d(p[1], p[2], p[3]) / p[0]) : Eigen::Vector3d(Eigen::Vector3d::Zero());
  Eigen::Matrix3d Io;
  Io << p[4], p[5], p[6], p[5], p[7], p[8], p[6], p[8], p[9];
  *Ic = Io - *m * (c->squaredNorm() * Eigen::Matrix3d::Identity() - *c * c->transpose());
}

ArmRegressor::ArmRegressor(const ArmModel& arm, const ArmJointTerms& terms)
    : terms_(terms), gravity_(arm.gravity_m_s2) {
  std::vector<std::string> links, joints;
  walk(
      arm,
      [&](const ArmSegment& s, const Eigen::Matrix3d& R0, const Eigen::Vector3d& p0) {
        bodies_.push_back({R0, p0, s.axis.normalized()});
        links.push_back(s.link_name);
        joints.push_back(s.joint_name);
      },
      [](int, const Eigen::Matrix<double, 10, 1>&) {});
  static const char* kLink[kLinkParameters] = {"m", "mx", "my", "mz", "Ixx", "Ixy", "Ixz", "Iyy", "Iyz", "Izz"};
  for (const auto& l : links)
    for (const char* k : kLink) names_.push_back(l + "." + k);
  for (const auto& j : joints) {
    if (terms_.armature) names_.push_back(j + ".Ia");
    if (terms_.viscous) names_.push_back(j + ".Fv");
    if (terms_.coulomb) names_.push_back(j + ".Fc");
    if (terms_.offset) names_.push_back(j + ".offset");
  }
}

std::string ArmRegressor::unit(int k) const {
  if (k >= joint_terms_begin()) {
    const std::string& n = names_[static_cast<size_t>(k)];
    const std::string term = n.substr(n.rfind('.') + 1);
    if (term == "Ia") return "kg m^2";
    if (term == "Fv") return "N m s/rad";
    return "N m";
  }
  const int i = k % kLinkParameters;
  return i == 0 ? "kg" : i < 4 ? "kg m" : "kg m^2";
}

void ArmRegressor::compute(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd,
                           Eigen::Ref<Eigen::MatrixXd> Y) const {
  const int n = dof();
  assert(q.size() == n && qd.size() == n && qdd.size() == n);
  assert(Y.rows() == n && Y.cols() == num_parameters());
  Y.setZero();
  // Forward pass: each body's rotation from its parent, and w, w', a in its own frame.
  Eigen::Matrix3d R[64];
  assert(n <= 64);
  Eigen::Vector3d w = Eigen::Vector3d::Zero(), dw = Eigen::Vector3d::Zero(), a = -gravity_;
  std::vector<Eigen::Matrix<double, 6, 10>> A(static_cast<size_t>(n));
  for (int k = 0; k < n; ++k) {
    const Body& b = bodies_[static_cast<size_t>(k)];
    R[k] = b.R0 * Eigen::AngleAxisd(q[k], b.axis).toRotationMatrix();
    const Eigen::Matrix3d Rt = R[k].transpose();
    const Eigen::Vector3d wp = Rt * w;
    const Eigen::Vector3d wk = wp + b.axis * qd[k];
    const Eigen::Vector3d dwk = Rt * dw + b.axis * qdd[k] + wp.cross(b.axis * qd[k]);
    const Eigen::Vector3d ak = Rt * (a + dw.cross(b.p0) + w.cross(w.cross(b.p0)));
    w = wk, dw = dwk, a = ak;
    Eigen::Matrix<double, 6, 10>& Ak = A[static_cast<size_t>(k)];
    Ak.setZero();
    const Eigen::Matrix3d Sw = skew(w);
    Ak.block<3, 1>(0, 0) = a;
    Ak.block<3, 3>(0, 1) = skew(dw) + Sw * Sw;
    Ak.block<3, 3>(3, 1) = -skew(a);
    Ak.block<3, 6>(3, 4) = inertia_map(dw) + Sw * inertia_map(w);
  }
  // Backward pass: link j's wrench carried to every joint i <= j, moment projected on axis i.
  Eigen::Matrix<double, 6, 10> U;
  for (int j = 0; j < n; ++j) {
    U = A[static_cast<size_t>(j)];
    for (int i = j; i >= 0; --i) {
      const Body& b = bodies_[static_cast<size_t>(i)];
      Y.block<1, kLinkParameters>(i, kLinkParameters * j) = b.axis.transpose() * U.bottomRows<3>();
      if (i == 0) break;
      const Eigen::Matrix<double, 3, 10> f = R[i] * U.topRows<3>();
      U.bottomRows<3>() = R[i] * U.bottomRows<3>() + skew(b.p0) * f;
      U.topRows<3>() = f;
    }
  }
  const int nt = terms_.count();
  for (int k = 0; k < n; ++k) {
    int c = joint_terms_begin() + nt * k;
    if (terms_.armature) Y(k, c++) = qdd[k];
    if (terms_.viscous) Y(k, c++) = qd[k];
    if (terms_.coulomb) Y(k, c++) = qd[k] > terms_.coulomb_rest_rad_s ? 1.0 : (qd[k] < -terms_.coulomb_rest_rad_s ? -1.0 : 0.0);
    if (terms_.offset) Y(k, c++) = 1.0;
  }
}

Eigen::MatrixXd ArmRegressor::compute(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                      const Eigen::VectorXd& qdd) const {
  Eigen::MatrixXd Y(dof(), num_parameters());
  compute(q, qd, qdd, Y);
  return Y;
}

Eigen::VectorXd ArmRegressor::parameters(const ArmModel& arm) const {
  Eigen::VectorXd pi = Eigen::VectorXd::Zero(num_parameters());
  walk(
      arm, [](const ArmSegment&, const Eigen::Matrix3d&, const Eigen::Vector3d&) {},
      [&](int body, const Eigen::Matrix<double, 10, 1>& p) {
        if (body < dof()) pi.segment<kLinkParameters>(kLinkParameters * body) += p;
      });
  const int nt = terms_.count();
  for (int k = 0; k < dof() && k < static_cast<int>(arm.motors.size()); ++k) {
    const JointParams& m = arm.motors[static_cast<size_t>(k)];
    int c = joint_terms_begin() + nt * k;
    if (terms_.armature) pi[c++] = m.gear_ratio * m.gear_ratio * m.motor_inertia_kg_m2;
    if (terms_.viscous) pi[c++] = m.gear_ratio * lump(m).B;
    if (terms_.coulomb)
      pi[c++] = k < static_cast<int>(arm.coulomb_friction_Nm.size()) ? arm.coulomb_friction_Nm[static_cast<size_t>(k)] : 0.0;
    if (terms_.offset) pi[c++] = 0.0;
  }
  return pi;
}

}  // namespace jointdyn::model
