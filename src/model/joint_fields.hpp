// jointdyn/model/joint_fields.hpp: the one table of a joint's numeric fields. Every place that
// names a joint field by text uses it: the config reader and every joint YAML writer (io),
// `--set` and `sweep --param` (cli), the design variables (design) and validate() (here).
// Order: each link-side total followed by its components (J, Jm, Jl, B, Bm, Bl), then the
// electrical constants, the gear ratio, the loop gain Kp and the controller's Kd, Ki, Tf, as
// configs/README.md lists them.
#pragma once
#include <string>
#include <vector>

#include "model/joint.hpp"

namespace jointdyn::model {

//! What validate() requires of a field's value (always finite as well).
enum class FieldBound {
  Positive,     //!< "> 0"
  NonNegative,  //!< ">= 0"
};

//! One numeric field of JointParams: how users name it, its unit and where it lives.
struct JointField {
  const char* name;         //!< short name: --set, sweep.param, design variables ("B", "Jm", "n")
  const char* key;          //!< YAML key in a joint: section ("damping_Nms_per_rad")
  const char* unit;         //!< "N m s/rad"; "" for the dimensionless gear ratio
  const char* unit_tag;     //!< "Nms_per_rad": the unit as the key (and CSV column names) end in it; ""
  const char* description;  //!< "link-side damping B", for messages and help
  double JointParams::*member;  //!< the field it reads and writes
  FieldBound bound;
  bool required;  //!< a config must give it (R, L, Kt, Ke); otherwise JointParams{}'s value is the default
  bool total;     //!< a link-side total (J, B): NaN means "not given, reflect the components"
};

//! The non-numeric keys of a joint: section.
constexpr const char* kJointNameKey = "name";
constexpr const char* kBackEmfConventionKey = "back_emf_convention";
constexpr const char* kControllerKey = "controller";

//! Every numeric field, in the order above (name and back_emf_convention are not numbers and
//! are handled by the reader and writer themselves).
const std::vector<JointField>& joint_fields();

//! The field with this short name or YAML key; nullptr when there is none.
const JointField* find_joint_field(const std::string& name_or_key);
//! The CSV column name of a field's value: the short name and its unit tag ("B_Nms_per_rad",
//! "J_kg_m2"; "n" for the dimensionless gear ratio), after the CSV convention `w_rad_s`, `pm_deg`.
std::string column_name(const JointField& f);
//! The field with this short name only (design variables take short names); nullptr otherwise.
const JointField* find_joint_field_by_name(const std::string& name);

//! Short names in table order ("J", "Jm", "Jl", "B", ...), for help texts and "did you mean".
const std::vector<std::string>& joint_field_names();
//! YAML keys in table order.
const std::vector<std::string>& joint_field_keys();
//! "J, Jm, Jl, B, Bm, Bl, R, L, Kt, Ke, n, Kp": the short names as one line of help text.
const std::string& joint_field_names_text();

//! "> 0" or ">= 0".
const char* to_string(FieldBound b);

//! The stored value (a total may be NaN = not given).
inline double field_value(const JointParams& p, const JointField& f) { return p.*f.member; }
inline void set_field(JointParams* p, const JointField& f, double v) { p->*f.member = v; }
//! The value the model uses: a total is the lumped link-side value (eq. 19) even when only the
//! components are given; every other field is its stored value.
double effective_value(const JointParams& p, const JointField& f);

//! The YAML word of a back-EMF convention ("physical", "paper_eq21") and its inverse (false when
//! the word is unknown); back_emf_convention_names() lists the words.
const char* to_string(BackEmfConvention c);
//! Whether the field takes part in this joint's model: Kd and Tf only with a PD or PID
//! controller, Ki only with PID; every other field always. The writers state only these (so a
//! P joint's YAML is what it was before the controller fields existed), and a reader, --set or
//! a design variable that gives one of the others is refused.
bool field_applies(const JointParams& p, const JointField& f);
//! The controller word ("p", "pd", "pid") and its inverse (false when unknown).
const char* to_string(ControllerKind c);
bool parse_controller(const std::string& word, ControllerKind* out);
const std::vector<std::string>& controller_names();
bool parse_back_emf_convention(const std::string& word, BackEmfConvention* out);
const std::vector<std::string>& back_emf_convention_names();

}  // namespace jointdyn::model
