// jointdyn/io/config/arm_config.cpp: YAML (+ URDF) -> model::ArmModel; keys in configs/README.md.
#include "io/config/arm_config.hpp"

#include <algorithm>
#include <cmath>
#include <Eigen/Geometry>
#include <map>
#include <filesystem>

#include "analysis/arm_simulation.hpp"
#include "core/error.hpp"
#include "io/config/joint_section.hpp"
#include "io/config/model_config.hpp"
#include "io/text/text.hpp"
#include "io/data/input_file.hpp"
#include "io/config/urdf_reader.hpp"
#include "io/config/yaml_reader.hpp"

namespace jointdyn::io {
namespace {

Eigen::Vector3d vec3(MapReader& r, const std::string& key) {
  const auto v = r.numbers(key, 3);
  if (v.size() != 3) throw InputError(r.where(key), "'" + r.prefix() + "." + key + "' should be [x, y, z]");
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

// [Ixx, Iyy, Izz] (principal axes along the frame) or [Ixx, Iyy, Izz, Ixy, Ixz, Iyz].
Eigen::Matrix3d inertia_of(MapReader& r, const std::string& key) {
  const auto v = r.numbers(key, 3);
  if (v.size() != 3 && v.size() != 6)
    throw InputError(r.where(key), "'" + r.prefix() + "." + key +
                                       "' should be [Ixx, Iyy, Izz] or [Ixx, Iyy, Izz, Ixy, Ixz, Iyz] (kg m^2)");
  Eigen::Matrix3d I = Eigen::Vector3d(v[0], v[1], v[2]).asDiagonal();
  if (v.size() == 6) {
    I(0, 1) = I(1, 0) = v[3];
    I(0, 2) = I(2, 0) = v[4];
    I(1, 2) = I(2, 1) = v[5];
  }
  return I;
}

double finite_number(MapReader& r, const std::string& key, double fallback) {
  const double v = r.number_or(key, fallback);
  if (!std::isfinite(v)) throw InputError(r.where(key), "'" + r.prefix() + "." + key + "' should be a finite number");
  return v;
}

// One row of arm.dh.links; `where` gets the row's inertia location (for the consistency check).
model::DhRow read_dh_row(MapReader& r, size_t i, std::string* where) {
  model::DhRow row;
  row.joint_name = r.string_or("joint", "joint" + std::to_string(i + 1));
  row.link_name = r.string_or("link", "link" + std::to_string(i + 1));
  row.d_m = finite_number(r, "d_m", 0.0);
  row.a_m = finite_number(r, "a_m", 0.0);
  row.alpha_rad = finite_number(r, "alpha_rad", 0.0);
  row.theta_rad = finite_number(r, "theta_rad", 0.0);
  if (r.has("range_rad")) {
    const auto rg = r.numbers("range_rad", 2);
    if (rg.size() != 2 || !(rg[0] <= rg[1]) || !std::isfinite(rg[0]) || !std::isfinite(rg[1]))
      throw InputError(r.where("range_rad"), "'" + r.prefix() + ".range_rad' should be [lo, hi] with lo <= hi (rad)");
    row.min_rad = rg[0];
    row.max_rad = rg[1];
    row.limited = true;
  } else {
    r.accept("range_rad");
  }
  row.mass_kg = r.number("mass_kg", "link mass, kg");
  row.com_m = r.has("com_m") ? vec3(r, "com_m") : Eigen::Vector3d::Zero();
  if (!r.has("com_m")) r.accept("com_m");
  row.inertia_kg_m2 = inertia_of(r, "inertia_kg_m2");
  *where = r.where("inertia_kg_m2");
  r.finish();
  return row;
}

void read_dh(MapReader& ar, ArmConfig* cfg, std::vector<std::string>* where) {
  MapReader dh(ar.map("dh"), cfg->path, "arm.dh", &cfg->sources);
  const std::string conv = dh.choice_or("convention", "standard", {"standard", "modified"});
  const YAML::Node links = dh.node("links");
  if (!links.IsDefined() || !links.IsSequence() || links.size() == 0)
    throw InputError(links.IsDefined() ? dh.where("links") : dh.where(),
                     "'arm.dh.links' should be a list of DH rows (- {d_m: .., a_m: .., alpha_rad: .., mass_kg: .., ...})");
  std::vector<model::DhRow> rows;
  std::map<std::string, size_t> joint_rows, link_rows;  // name -> 1-based row
  for (size_t i = 0; i < links.size(); ++i) {
    MapReader r(links[i], cfg->path, "arm.dh.links[" + std::to_string(i) + "]", &cfg->sources);
    where->emplace_back();
    rows.push_back(read_dh_row(r, i, &where->back()));
    // arm.joints.NAME finds a joint by name: a second joint of one name would take the first's motor.
    for (const auto* name : {&rows[i].joint_name, &rows[i].link_name}) {
      const auto first = (name == &rows[i].joint_name ? joint_rows : link_rows).emplace(*name, i + 1);
      if (!first.second)
        throw InputError(r.where(), "DH row " + std::to_string(i + 1) + " has the name '" + *name + "' of row " +
                                        std::to_string(first.first->second) + "; each joint and link needs its own name");
    }
  }
  dh.finish();
  cfg->arm.segments =
      model::dh_segments(rows, conv == "standard" ? model::DhConvention::Standard : model::DhConvention::Modified);
  cfg->arm.base_link = ar.string_or("base_link", "base_link");
  cfg->arm.tip_link = ar.string_or("tip_link", rows.back().link_name);
  cfg->description = "dh " + conv;
}

void read_urdf(MapReader& ar, ArmConfig* cfg, std::vector<std::string>* where) {
  const std::string rel = ar.string_or("urdf", "");
  if (!ar.has("base_link") || !ar.has("tip_link"))
    throw InputError(ar.where(), "an arm from a URDF needs 'arm.base_link' and 'arm.tip_link' (link names)");
  cfg->arm.base_link = ar.string_or("base_link", "");
  cfg->arm.tip_link = ar.string_or("tip_link", "");
  std::filesystem::path p(rel);
  if (p.is_relative()) p = std::filesystem::path(cfg->path).parent_path() / p;
  const std::string file = p.lexically_normal().string();
  if (const std::string problem = regular_file_problem(file); !problem.empty())
    throw InputError(ar.where("urdf"), "'arm.urdf' = \"" + rel + "\": " + problem + " (" + file +
                                           "; a relative path is relative to this config)");
  cfg->arm.segments = read_urdf_chain(file, cfg->arm.base_link, cfg->arm.tip_link);
  if (cfg->arm.segments.empty())
    throw InputError(ar.where("tip_link"), "no joints between base_link and tip_link");
  for (const auto& s : cfg->arm.segments) where->push_back(file + ": link '" + s.link_name + "'");
  cfg->description = "urdf " + file;
}

// Mass/CoM/inertia of every link: errors throw at the link, warnings are kept.
void check_links(ArmConfig* cfg, const std::vector<std::string>& where, bool urdf) {
  for (size_t i = 0; i < cfg->arm.segments.size(); ++i) {
    const model::ArmSegment& s = cfg->arm.segments[i];
    const auto c = model::check_inertia(s.mass_kg, s.com_m, s.inertia_kg_m2);
    if (c.message.empty()) continue;
    const std::string text = urdf ? where[i] + ": " + c.message : where[i] + ": link '" + s.link_name + "': " + c.message;
    if (c.error) throw InputError("", text);
    cfg->warnings.push_back(text);
  }
}

void read_motors(MapReader& ar, ArmConfig* cfg) {
  const model::ControllerKind arm_controller = read_controller(ar, model::ControllerKind::P);
  MapReader jr(ar.map("joints"), cfg->path, "arm.joints", &cfg->sources);
  std::vector<std::string> names;
  for (const auto* s : cfg->arm.moving()) names.push_back(s->joint_name);
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  for (const auto& kv : ar.map("joints")) {
    const std::string key = kv.first.Scalar();
    if (cfg->arm.joint_index(key) >= 0) continue;
    // A misspelled section most likely names a joint that has none (joint4: in place of joint3:).
    std::vector<std::string> without;
    for (const auto& n : names)
      if (!jr.has(n)) without.push_back(n);
    std::string hint = closest_match(key, without);
    if (hint.empty()) hint = closest_match(key, names);
    bool is_fixed = false;
    for (const auto& s : cfg->arm.segments) is_fixed = is_fixed || (s.fixed && s.joint_name == key);
    throw InputError(where_of(cfg->path, kv.first),
                     "'arm.joints." + key + "': " + (is_fixed ? "a fixed joint has no motor" : "no such joint in the arm") +
                         (hint.empty() ? "" : " (did you mean '" + hint + "'?)") + "; moving joints: " + list);
  }
  std::map<std::string, std::string> where;
  for (const auto& name : names) {
    if (!jr.has(name)) {  // held by its gearbox: a placeholder motor that adds nothing (Jm 0, n 1)
      model::JointParams p;
      p.name = name;
      p.resistance_ohm = p.inductance_H = p.torque_constant_Nm_per_A = p.back_emf_V_s_per_rad = 0.0;
      cfg->full.motors.push_back(p);
      cfg->full.coulomb_friction_Nm.push_back(0.0);
      cfg->motorised.push_back(false);
      cfg->held_joints.push_back(name);
      continue;
    }
    MapReader r(jr.map(name), cfg->path, "arm.joints." + name, &cfg->sources);
    if (r.has("name")) throw InputError(r.where("name"), "'arm.joints." + name + ".name': the key is the joint's name");
    if (r.has("link_inertia_kg_m2"))
      throw InputError(r.where("link_inertia_kg_m2"), "'arm.joints." + name +
                                                          ".link_inertia_kg_m2': the link inertia comes from the links");
    const double fc = r.number_or("coulomb_friction_Nm", 0.0);
    if (!(fc >= 0.0 && std::isfinite(fc)))
      throw InputError(r.where("coulomb_friction_Nm"), "'arm.joints." + name + ".coulomb_friction_Nm' = " +
                                                           format_double(fc) +
                                                           " should be >= 0 (N m, link side: |n| times the motor's Tc)");
    bool given = false;
    model::JointParams p = read_joint(r, name, true, &given, &where, arm_controller);
    p.name = name;
    cfg->drives.push_back(read_drive(r, p, &cfg->warnings));
    r.finish();
    const auto issues = model::validate(p);
    if (!issues.empty())
      throw InputError(r.where(issues.front().field), "'arm.joints." + name + "." + issues.front().field + "' = " +
                                                          format_double(issues.front().value) + " should be " +
                                                          issues.front().expected);
    cfg->full.motors.push_back(p);
    cfg->full.coulomb_friction_Nm.push_back(fc);
    cfg->motorised.push_back(true);
  }
  if (cfg->held_joints.size() == names.size())
    throw InputError(jr.where(), "no joint has motor data: add 'arm.joints.<name>' (motor_inertia_kg_m2, "
                                 "resistance_ohm, ..., gear_ratio) for the joints with motors (moving joints: " +
                                     list + "); the others are held by their gearbox");
  jr.finish();
}

// The angle a held joint rests at when arm.hold_rad does not say: 0, or the middle of its range
// when 0 is outside it.
double default_hold(const model::ArmSegment& s) {
  return (s.min_rad <= 0.0 && s.max_rad >= 0.0) ? 0.0 : 0.5 * (s.min_rad + s.max_rad);
}

void read_holds(MapReader& ar, ArmConfig* cfg) {
  const auto moving = cfg->full.moving();
  for (size_t k = 0; k < moving.size(); ++k)
    if (!cfg->motorised[k]) cfg->held_rad.push_back(default_hold(*moving[k]));
  if (!ar.has("hold_rad")) {
    ar.accept("hold_rad");
    return;
  }
  MapReader hr(ar.map("hold_rad"), cfg->path, "arm.hold_rad", &cfg->sources);
  for (const auto& kv : ar.map("hold_rad")) {
    const std::string key = kv.first.Scalar();
    const auto it = std::find(cfg->held_joints.begin(), cfg->held_joints.end(), key);
    if (it == cfg->held_joints.end()) {
      const bool motor = cfg->full.joint_index(key) >= 0;
      std::string held;
      for (const auto& n : cfg->held_joints) held += (held.empty() ? "" : ", ") + n;
      throw InputError(where_of(cfg->path, kv.first),
                       "'arm.hold_rad." + key + "': " +
                           (motor ? "the joint has motor data (arm.joints), so it is not held"
                                  : "no such joint in the arm") +
                           "; held joints: " + (held.empty() ? "none" : held));
    }
    const size_t h = static_cast<size_t>(it - cfg->held_joints.begin());
    const double v = hr.number(key, "angle a held joint is locked at, rad");
    const model::ArmSegment& s = *moving[static_cast<size_t>(cfg->full.joint_index(key))];
    if (!std::isfinite(v) || (s.limited && (v < s.min_rad || v > s.max_rad)))
      throw InputError(hr.where(key), "'arm.hold_rad." + key + "' = " + format_double(v) +
                                          " should be a finite angle" +
                                          (s.limited ? " in the joint's range [" + format_double(s.min_rad) + ", " +
                                                           format_double(s.max_rad) + "] (rad)"
                                                     : " (rad)"));
    cfg->held_rad[h] = v;
  }
  hr.finish();
}

// cfg->arm from cfg->full: each held joint a fixed joint turned by its angle, the motors of the others.
void rebuild_arm(ArmConfig* cfg) {
  cfg->arm = cfg->full;
  cfg->arm.motors.clear();
  cfg->arm.coulomb_friction_Nm.clear();
  size_t k = 0, h = 0;
  for (auto& s : cfg->arm.segments) {
    if (s.fixed) continue;
    if (cfg->motorised[k]) {
      cfg->arm.motors.push_back(cfg->full.motors[k]);
      cfg->arm.coulomb_friction_Nm.push_back(cfg->full.coulomb_friction_Nm[k]);
    } else {
      // T = [R, p] Rot(axis, q): at a fixed q the joint is the fixed frame [R Rot(axis, q), p].
      s.origin_rotation = s.origin_rotation * Eigen::AngleAxisd(cfg->held_rad[h++], s.axis.normalized()).toRotationMatrix();
      s.fixed = true;
    }
    ++k;
  }
}

}  // namespace

Eigen::VectorXd full_pose(const ArmConfig& cfg, const Eigen::VectorXd& q) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(cfg.motorised.size()));
  Eigen::Index m = 0;
  size_t h = 0;
  for (size_t k = 0; k < cfg.motorised.size(); ++k)
    out[static_cast<Eigen::Index>(k)] = cfg.motorised[k] ? q[m++] : cfg.held_rad[h++];
  return out;
}

void hold_at(ArmConfig* cfg, const std::vector<double>& held_rad, const std::string& flag) {
  if (held_rad.size() != cfg->held_joints.size())
    throw InputError(flag, "expected " + std::to_string(cfg->held_joints.size()) + " angles for the held joints, got " +
                               std::to_string(held_rad.size()));
  for (double v : held_rad)
    if (!std::isfinite(v)) throw InputError(flag, "a held joint's angle should be finite");
  cfg->held_rad = held_rad;
  rebuild_arm(cfg);
}

std::vector<double> split_full_pose(ArmConfig* cfg, const std::vector<double>& q, const std::string& flag) {
  if (cfg->held_joints.empty() || static_cast<int>(q.size()) != cfg->full.dof()) return q;
  std::vector<double> motorised, held;
  for (size_t k = 0; k < q.size(); ++k) (cfg->motorised[k] ? motorised : held).push_back(q[k]);
  hold_at(cfg, held, flag);
  return motorised;
}

std::string held_joints_line(const ArmConfig& cfg) {
  if (cfg.held_joints.empty()) return "";
  std::string s = std::string(kHeldJointsNote) + ":";
  for (size_t h = 0; h < cfg.held_joints.size(); ++h)
    s += (h ? ", " : " ") + cfg.held_joints[h] + " at " + format_double(cfg.held_rad[h]) + " rad";
  return s;
}

bool is_rigid_body_arm_config(const std::string& path) {
  const YAML::Node root = load_yaml_file(path);
  const YAML::Node arm = root["arm"];
  return arm.IsDefined() && arm.IsMap() && (arm["urdf"].IsDefined() || arm["dh"].IsDefined());
}

ArmConfig load_arm_config(const std::string& path) {
  ArmConfig cfg;
  cfg.path = path;
  const YAML::Node root = load_yaml_file(path);
  MapReader top(root, path, "", &cfg.sources);
  for (const auto& s : known_sections()) top.accept(s);
  top.finish();
  if (!top.has("arm"))
    throw InputError(top.where(), "config has no 'arm:' section (an arm: with urdf: or dh:, see configs/README.md)");
  cfg.analysis = read_analysis(root, path, &cfg.sources);
  MapReader ar(top.map("arm"), path, "arm", &cfg.sources);
  cfg.feedforward = ar.choice_or("feedforward", "none", analysis::feedforward_names());
  if (ar.has("links") && !ar.has("dh") && !ar.has("urdf"))
    throw InputError(ar.where("links"),
                     "'arm.links' is the rod form read by margins/design; `jointdyn arm` needs the links as "
                     "rigid bodies: convert to arm.dh (each rod a DH row with mass_kg, com_m, inertia_kg_m2 = "
                     "[0, m L^2/12, m L^2/12]) as configs/paper_arm_dh.yaml does, or point arm.urdf at a URDF");
  if (ar.has("dh") == ar.has("urdf"))
    throw InputError(ar.where(), "give exactly one of 'arm.urdf' (a URDF file) or 'arm.dh' (a DH table)");
  cfg.arm.name = ar.string_or("name", std::filesystem::path(path).stem().string());
  std::vector<std::string> where;
  const bool urdf = ar.has("urdf");
  if (urdf) read_urdf(ar, &cfg, &where);
  else read_dh(ar, &cfg, &where);
  check_links(&cfg, where, urdf);
  if (ar.has("gravity_m_s2")) {
    cfg.arm.gravity_m_s2 = vec3(ar, "gravity_m_s2");
    if (!cfg.arm.gravity_m_s2.allFinite())
      throw InputError(ar.where("gravity_m_s2"), "'arm.gravity_m_s2' should be finite [gx, gy, gz] (m/s^2)");
  } else {
    ar.accept("gravity_m_s2");
    cfg.sources.set("arm.gravity_m_s2", "[0, 0, -9.81]", "default");
  }
  if (cfg.arm.dof() == 0) throw InputError(ar.where(), "the arm has no moving joints");
  cfg.full = cfg.arm;
  read_motors(ar, &cfg);
  ar.accept("identify");  // arm.identify: read by io/config/arm_identify_options.hpp (the arm fit's settings)
  read_holds(ar, &cfg);
  rebuild_arm(&cfg);
  ar.finish();
  return cfg;
}

}  // namespace jointdyn::io
