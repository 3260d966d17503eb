// jointdyn/io/config/urdf_reader.cpp: the only urdfdom code. urdfdom reports its errors through
// console_bridge; they are captured here and quoted in the InputError instead of going to stderr,
// and any error fails the read (urdfdom returns a model with a zero inertial when it cannot parse
// one: "inertia element ixx is not a valid double").
#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>

#include <cmath>
#include <map>
#include <set>

#include "core/error.hpp"
#include "io/data/input_file.hpp"
#include "io/config/urdf_reader.hpp"

namespace jointdyn::io {
namespace {

// Collects urdfdom's messages while it parses (console_bridge's handler is process-wide).
class Capture : public console_bridge::OutputHandler {
 public:
  Capture() { console_bridge::useOutputHandler(this); }
  ~Capture() override { console_bridge::restorePreviousOutputHandler(); }
  Capture(const Capture&) = delete;
  Capture& operator=(const Capture&) = delete;
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) errors_ += (errors_.empty() ? "" : "; ") + text;
  }
  //! urdfdom's error messages; some errors (an unparsable inertia) still return a model.
  const std::string& errors() const { return errors_; }

 private:
  std::string errors_;
};

Eigen::Matrix3d rotation_of(const urdf::Rotation& r) {
  return Eigen::Quaterniond(r.w, r.x, r.y, r.z).normalized().toRotationMatrix();
}
Eigen::Vector3d vector_of(const urdf::Vector3& v) { return Eigen::Vector3d(v.x, v.y, v.z); }

const char* type_name(int type) {
  switch (type) {
    case urdf::Joint::PRISMATIC: return "prismatic";
    case urdf::Joint::FLOATING: return "floating";
    case urdf::Joint::PLANAR: return "planar";
    default: return "unknown";
  }
}

// A link that two joints name as child closes a loop (urdfdom keeps the last parent silently).
void check_single_parents(const urdf::ModelInterface& m, const std::string& file) {
  std::map<std::string, std::string> parent_joint;
  for (const auto& kv : m.joints_) {
    const urdf::Joint& j = *kv.second;
    const auto seen = parent_joint.emplace(j.child_link_name, j.name);
    if (!seen.second)
      throw InputError(file, "link '" + j.child_link_name + "' is the child of joints '" + seen.first->second +
                                 "' and '" + j.name + "': a loop (a URDF describes a tree)");
  }
}

model::ArmSegment segment_of(const urdf::Link& link, const urdf::Joint& j, const std::string& file) {
  model::ArmSegment s;
  s.joint_name = j.name;
  s.link_name = link.name;
  const std::string what = "joint '" + j.name + "'";
  if (j.type == urdf::Joint::FIXED) {
    s.fixed = true;
  } else if (j.type == urdf::Joint::REVOLUTE || j.type == urdf::Joint::CONTINUOUS) {
    const Eigen::Vector3d axis = vector_of(j.axis);
    if (!(axis.norm() > 0.0) || !axis.allFinite())
      throw InputError(file, what + ": <axis xyz> should be a nonzero vector");
    s.axis = axis.normalized();
    if (j.type == urdf::Joint::REVOLUTE) {
      if (!j.limits) throw InputError(file, what + ": a revolute joint needs <limit lower upper>");
      s.min_rad = j.limits->lower;
      s.max_rad = j.limits->upper;
      s.limited = true;
      if (!(s.min_rad <= s.max_rad) || !std::isfinite(s.min_rad) || !std::isfinite(s.max_rad))
        throw InputError(file, what + ": <limit> should have finite lower <= upper");
    }
  } else {
    throw InputError(file, what + " is " + type_name(j.type) + "; only revolute, continuous and fixed joints");
  }
  const urdf::Pose& o = j.parent_to_joint_origin_transform;
  s.origin_rotation = rotation_of(o.rotation);
  s.origin_m = vector_of(o.position);
  if (link.inertial) {
    const urdf::Inertial& in = *link.inertial;
    const Eigen::Matrix3d R = rotation_of(in.origin.rotation);
    Eigen::Matrix3d I;
    I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    s.mass_kg = in.mass;
    s.com_m = vector_of(in.origin.position);
    s.inertia_kg_m2 = R * I * R.transpose();
  }
  return s;
}

// "<link" elements in the text (comments included: an over-count only refuses earlier). urdfdom
// recurses once per link when it builds the tree, and 200 000 links overflow the stack.
size_t count_links(const std::string& text) {
  size_t n = 0;
  for (size_t p = text.find("<link"); p != std::string::npos; p = text.find("<link", p + 5)) {
    const char c = p + 5 < text.size() ? text[p + 5] : '\0';
    if (c == ' ' || c == '>' || c == '/' || c == '\t' || c == '\n' || c == '\r') ++n;
  }
  return n;
}

}  // namespace

std::vector<model::ArmSegment> read_urdf_chain(const std::string& file, const std::string& base_link,
                                               const std::string& tip_link) {
  urdf::ModelInterfaceSharedPtr m;
  {
    Capture capture;
    const std::string text = read_input_file(file, "URDF", max_config_bytes(), "JOINTDYN_MAX_CONFIG_BYTES");
    if (const size_t links = count_links(text); links > max_urdf_links())
      throw InputError(file, "URDF has " + std::to_string(links) + " links, over the limit of " +
                                 std::to_string(max_urdf_links()) + " (raise it with JOINTDYN_MAX_URDF_LINKS=N)");
    m = urdf::parseURDF(text);
    if (!m || !capture.errors().empty())
      throw InputError(file, "not a valid URDF" + (capture.errors().empty() ? std::string() : ": " + capture.errors()));
  }
  check_single_parents(*m, file);
  for (const std::string* name : {&base_link, &tip_link})
    if (!m->getLink(*name))
      throw InputError(file, "no link named '" + *name + "' (robot '" + m->getName() + "')");
  std::vector<model::ArmSegment> reversed;
  std::set<std::string> visited;
  urdf::LinkConstSharedPtr link = m->getLink(tip_link);
  while (link && link->name != base_link) {
    if (!visited.insert(link->name).second)
      throw InputError(file, "link '" + link->name + "' is its own ancestor: a loop (a URDF describes a tree)");
    if (!link->parent_joint)
      throw InputError(file, "link '" + tip_link + "' is not below link '" + base_link + "' (reached the root '" +
                                 link->name + "')");
    reversed.push_back(segment_of(*link, *link->parent_joint, file));
    link = m->getLink(link->parent_joint->parent_link_name);
  }
  if (!link) throw InputError(file, "link '" + tip_link + "' is not below link '" + base_link + "'");
  return std::vector<model::ArmSegment>(reversed.rbegin(), reversed.rend());
}

}  // namespace jointdyn::io
