// jointdyn/model/arm_model.cpp: DH tables to URDF-form segments; link inertia consistency.
#include "model/arm_model.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace jointdyn::model {

int ArmModel::dof() const {
  int n = 0;
  for (const auto& s : segments) n += s.fixed ? 0 : 1;
  return n;
}

std::vector<const ArmSegment*> ArmModel::moving() const {
  std::vector<const ArmSegment*> out;
  for (const auto& s : segments)
    if (!s.fixed) out.push_back(&s);
  return out;
}

int ArmModel::joint_index(const std::string& joint_name) const {
  int k = 0;
  for (const auto& s : segments) {
    if (s.fixed) continue;
    if (s.joint_name == joint_name) return k;
    ++k;
  }
  return -1;
}

Eigen::Matrix3d rpy_rotation(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

namespace {
Eigen::Matrix3d rot_x(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix(); }
Eigen::Matrix3d rot_z(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

ArmSegment segment_of(const DhRow& r) {
  ArmSegment s;
  s.joint_name = r.joint_name;
  s.link_name = r.link_name;
  s.min_rad = r.min_rad;
  s.max_rad = r.max_rad;
  s.limited = r.limited;
  s.mass_kg = r.mass_kg;
  s.axis = Eigen::Vector3d::UnitZ();
  return s;
}
}  // namespace

std::vector<ArmSegment> dh_segments(const std::vector<DhRow>& rows, DhConvention convention) {
  std::vector<ArmSegment> out;
  if (convention == DhConvention::Modified) {
    for (const DhRow& r : rows) {
      ArmSegment s = segment_of(r);
      // Rx(alpha) Tx(a) Rz(theta) Tz(d), then Rz(q): Rz(q) commutes with Tz(d).
      s.origin_rotation = rot_x(r.alpha_rad) * rot_z(r.theta_rad);
      s.origin_m = Eigen::Vector3d(r.a_m, 0.0, 0.0) + rot_x(r.alpha_rad) * Eigen::Vector3d(0.0, 0.0, r.d_m);
      s.com_m = r.com_m;
      s.inertia_kg_m2 = r.inertia_kg_m2;
      out.push_back(s);
    }
    return out;
  }
  // Standard: the segment's frame is frame i-1 turned by q + theta about z; the fixed
  // F_i = Tz(d) Tx(a) Rx(alpha) is where link i's data live and where joint i+1 starts.
  Eigen::Matrix3d prev_R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d prev_p = Eigen::Vector3d::Zero();
  for (const DhRow& r : rows) {
    ArmSegment s = segment_of(r);
    s.origin_rotation = prev_R * rot_z(r.theta_rad);
    s.origin_m = prev_p;
    const Eigen::Matrix3d F_R = rot_x(r.alpha_rad);
    const Eigen::Vector3d F_p(r.a_m, 0.0, r.d_m);
    s.com_m = F_R * r.com_m + F_p;
    s.inertia_kg_m2 = F_R * r.inertia_kg_m2 * F_R.transpose();
    out.push_back(s);
    prev_R = F_R;
    prev_p = F_p;
  }
  return out;
}

InertiaCheck check_inertia(double m, const Eigen::Vector3d& c, const Eigen::Matrix3d& I) {
  InertiaCheck r;
  std::ostringstream msg;
  msg.precision(6);
  if (!std::isfinite(m) || !c.allFinite() || !I.allFinite()) {
    r.error = true;
    r.message = "mass, centre of mass and inertia must be finite numbers (found NaN or inf)";
    return r;
  }
  // Far outside any arm (a 1000 t link, a centre of mass a km away): the torques would overflow
  // to inf or mean nothing, so refused rather than printed as "-".
  if (m > 1e6 || c.cwiseAbs().maxCoeff() > 1e3 || I.cwiseAbs().maxCoeff() > 1e6) {
    r.error = true;
    msg << "mass " << m << " kg, centre of mass " << c.cwiseAbs().maxCoeff() << " m or inertia "
        << I.cwiseAbs().maxCoeff() << " kg m^2 is far outside any arm (limits 1e6 kg, 1e3 m, 1e6 kg m^2)";
    r.message = msg.str();
    return r;
  }
  if (m < 0.0) {
    r.error = true;
    msg << "mass " << m << " kg should be >= 0";
    r.message = msg.str();
    return r;
  }
  const double scale = std::max(I.cwiseAbs().maxCoeff(), 1e-300);
  if ((I - I.transpose()).cwiseAbs().maxCoeff() > 1e-12 * scale) {
    r.error = true;
    r.message = "inertia tensor is not symmetric";
    return r;
  }
  Eigen::Vector3d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I, Eigen::EigenvaluesOnly).eigenvalues();
  for (int k = 0; k < 3; ++k)  // rounding of a rotated tensor (1e-33 for a zero moment) reads as 0
    if (std::abs(ev[k]) < 1e-14 * scale) ev[k] = 0.0;
  const double tr = std::max(I.trace(), 0.0);
  if (ev[0] < -1e-12 * std::max(tr, scale)) {
    r.error = true;
    msg << "inertia tensor has a negative eigenvalue " << ev[0] << " kg m^2 (eigenvalues " << ev[0] << ", " << ev[1]
        << ", " << ev[2] << "); no body has that";
    r.message = msg.str();
    return r;
  }
  // Principal moments: each must be <= the sum of the other two (ev sorted ascending).
  if (ev[2] > (ev[0] + ev[1]) * (1.0 + 1e-9) + 1e-15 * scale) {
    msg << "principal moments " << ev[0] << ", " << ev[1] << ", " << ev[2]
        << " kg m^2 break the triangle inequality (largest <= sum of the other two)";
    if (ev[0] <= 1e-12 * scale) msg << "; the tensor is only positive semi-definite";
    msg << ": not a physical body; loaded as given";
    r.message = msg.str();
  }
  return r;
}

}  // namespace jointdyn::model
