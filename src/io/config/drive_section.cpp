// jointdyn/io/config/drive_section.cpp: the drive keys of a joint map (model/drive.hpp), shared by the
// joint and rod-arm configs (model_config.cpp) and the rigid-body arm config (arm_config.cpp).
#include "core/error.hpp"
#include "io/config/joint_section.hpp"
#include "io/text/text.hpp"

namespace jointdyn::io {

model::DriveLimits read_drive(MapReader& r, const model::JointParams& motor, std::vector<std::string>* warnings) {
  model::DriveLimits d;
  for (const model::DriveField& f : model::drive_fields()) {
    if (!r.has(f.key)) {
      r.accept(f.key);
      continue;
    }
    const double v = r.number(f.key, f.description);
    if (!(v > 0.0 && std::isfinite(v)))
      throw InputError(r.where(f.key), "'" + r.prefix() + "." + f.key + "' = " + format_double(v) + " should be > 0 (" +
                                           f.unit + ", " + f.description + "; leave it out when unknown)");
    d.*f.member = v;
  }
  if (!warnings) return d;
  for (const std::string& w : model::drive_plausibility_warnings(d, motor)) {
    const std::string key = w.substr(0, w.find(' '));
    warnings->push_back(r.where(key) + ": '" + r.prefix() + "." + w.substr(0, w.find(' ')) + "'" + w.substr(w.find(' ')));
  }
  return d;
}

}  // namespace jointdyn::io
