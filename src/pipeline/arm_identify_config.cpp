// jointdyn/pipeline/arm_identify_config.cpp: the physically consistent set of an arm fit written
// as an arm config and its URDF (pipeline/arm_identify.hpp, consistent_arm_config).
#include <Eigen/Geometry>

#include <cmath>
#include <filesystem>
#include <sstream>

#include "io/config/arm_log_mapping.hpp"
#include "io/writers/joint_writer.hpp"
#include "model/drive.hpp"
#include "pipeline/arm_identify.hpp"

namespace jointdyn::pipeline {
namespace {

std::string num(double v) { return io::yaml_number(v); }

std::string xyz(const Eigen::Vector3d& v) { return num(v.x()) + " " + num(v.y()) + " " + num(v.z()); }

// URDF roll-pitch-yaw of R = Rz(yaw) Ry(pitch) Rx(roll).
std::string rpy(const Eigen::Matrix3d& R) {
  const Eigen::Vector3d ypr = R.eulerAngles(2, 1, 0);
  return num(ypr[2]) + " " + num(ypr[1]) + " " + num(ypr[0]);
}

std::string urdf_of(const ArmFitRun& run) {
  const model::ArmModel& arm = run.cfg.arm;
  std::ostringstream u;
  u << "<?xml version=\"1.0\"?>\n<!-- " << arm.name
    << " as identified by `jointdyn fit`: the physically consistent set nearest to the base solution. -->\n"
    << "<robot name=\"" << arm.name << "_identified\">\n  <link name=\"" << arm.base_link << "\"/>\n";
  std::string parent = arm.base_link;
  int body = -1;
  for (const model::ArmSegment& s : arm.segments) {
    u << "  <link name=\"" << s.link_name << "\">\n";
    if (!s.fixed) {
      ++body;
      double m;
      Eigen::Vector3d c;
      Eigen::Matrix3d I;
      model::link_inertials(run.consistent.pi.segment<10>(10 * body), &m, &c, &I);
      u << "    <inertial>\n      <origin xyz=\"" << xyz(c) << "\" rpy=\"0 0 0\"/>\n      <mass value=\"" << num(m)
        << "\"/>\n      <inertia ixx=\"" << num(I(0, 0)) << "\" ixy=\"" << num(I(0, 1)) << "\" ixz=\"" << num(I(0, 2))
        << "\" iyy=\"" << num(I(1, 1)) << "\" iyz=\"" << num(I(1, 2)) << "\" izz=\"" << num(I(2, 2)) << "\"/>\n    </inertial>\n";
    }  // a fixed link's inertial is lumped into the moving link before it
    u << "  </link>\n";
    const char* type = s.fixed ? "fixed" : s.limited ? "revolute" : "continuous";
    u << "  <joint name=\"" << s.joint_name << "\" type=\"" << type << "\">\n    <parent link=\"" << parent
      << "\"/>\n    <child link=\"" << s.link_name << "\"/>\n    <origin xyz=\"" << xyz(s.origin_m) << "\" rpy=\""
      << rpy(s.origin_rotation) << "\"/>\n";
    if (!s.fixed) u << "    <axis xyz=\"" << xyz(s.axis) << "\"/>\n";
    if (!s.fixed && s.limited)
      u << "    <limit lower=\"" << num(s.min_rad) << "\" upper=\"" << num(s.max_rad) << "\" effort=\"0\" velocity=\"0\"/>\n";
    u << "  </joint>\n";
    parent = s.link_name;
  }
  u << "</robot>\n";
  return u.str();
}

}  // namespace

ArmConfigFiles consistent_arm_config(const ArmFitRun& run, const std::string& yaml_path) {
  ArmConfigFiles f;
  const std::filesystem::path yp(yaml_path);
  f.urdf_path = (yp.parent_path() / (yp.stem().string() + ".urdf")).string();
  f.urdf = urdf_of(run);
  const model::ArmModel& arm = run.cfg.arm;
  const model::ArmJointTerms& t = run.request.terms;
  const int nt = t.count();
  std::ostringstream y, offsets;
  y.precision(6);
  y << "# " << arm.name << " as identified by `jointdyn fit` from " << run.request.data.size()
    << " log(s): the physically consistent set nearest to the base solution (its torques within "
    << io::format_number(run.consistent.torque_difference_pct) << " % of the base solution's).\n"
    << "# Rotor inertia n^2 Jm and viscous friction n^2 Bm identified as armature and Fv (link side).\n";
  y << "arm:\n  name: " << io::yaml_quoted(arm.name + "_identified") << "\n  urdf: "
    << io::yaml_quoted(std::filesystem::path(f.urdf_path).filename().string()) << "\n  base_link: " << io::yaml_quoted(arm.base_link)
    << "\n  tip_link: " << io::yaml_quoted(arm.tip_link) << "\n  gravity_m_s2: [" << num(arm.gravity_m_s2.x()) << ", "
    << num(arm.gravity_m_s2.y()) << ", " << num(arm.gravity_m_s2.z()) << "]\n  joints:\n";
  const auto moving = arm.moving();
  for (size_t k = 0; k < moving.size(); ++k) {
    model::JointParams p = arm.motors[k];
    const double n2 = p.gear_ratio * p.gear_ratio;
    int c = run.regressor.joint_terms_begin() + nt * static_cast<int>(k);
    const double Ia = t.armature ? run.consistent.pi[c++] : n2 * p.motor_inertia_kg_m2;
    const double Fv = t.viscous ? run.consistent.pi[c++] : n2 * p.motor_damping_Nms_per_rad;
    const double Fc = t.coulomb ? run.consistent.pi[c++] : 0.0;
    if (t.offset) offsets << (offsets.tellp() > 0 ? ", " : "") << moving[k]->joint_name << " " << io::format_number(run.consistent.pi[c++]) << " N m";
    p.motor_inertia_kg_m2 = Ia / n2;
    p.motor_damping_Nms_per_rad = Fv / n2;
    p.link_damping_Nms_per_rad = 0.0;
    p.link_inertia_kg_m2 = 0.0;
    p.total_damping_Nms_per_rad = p.total_inertia_kg_m2 = std::numeric_limits<double>::quiet_NaN();
    io::JointYamlOptions jo;
    jo.indent = 6;
    jo.write_name = false;
    jo.arm_joint = true;
    y << "    " << moving[k]->joint_name << ":\n" << io::joint_yaml(p, jo) << "      coulomb_friction_Nm: " << num(Fc) << "\n";
    if (k < run.cfg.drives.size())  // the drive's ratings, as the source config gives them (design --move checks them)
      for (const model::DriveField& d : model::drive_fields())
        if (model::DriveLimits::given(run.cfg.drives[k].*d.member)) y << "      " << d.key << ": " << num(run.cfg.drives[k].*d.member) << "\n";
  }
  if (t.offset) y << "# Torque offsets identified (not part of an arm config): " << offsets.str() << "\n";
  std::vector<std::string> names;  // the source's data: section, so the same logs read with this config
  for (const auto* s : moving) names.push_back(s->joint_name);
  y << io::arm_log_mapping_yaml(io::load_arm_log_mapping(run.cfg.path, names));
  f.yaml = y.str();
  return f;
}

}  // namespace jointdyn::pipeline
