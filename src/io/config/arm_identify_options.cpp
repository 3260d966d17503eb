// jointdyn/io/config/arm_identify_options.cpp: arm.identify of an arm config (io/config/arm_identify_options.hpp).
#include "io/config/arm_identify_options.hpp"

#include <algorithm>

#include "core/error.hpp"
#include "io/text/text.hpp"
#include "io/config/yaml_reader.hpp"

namespace jointdyn::io {

ArmIdentifyOptions load_arm_identify_options(const std::string& path, const std::vector<std::string>& links) {
  ArmIdentifyOptions o;
  const YAML::Node root = load_yaml_file(path);
  if (!root["arm"].IsMap() || !root["arm"]["identify"].IsDefined()) return o;
  ConfigSources sources;
  MapReader arm(root["arm"], path, "arm", &sources);
  MapReader id(arm.map("identify"), path, "arm.identify", &sources);
  o.com_boxes.assign(links.size(), {});
  o.where.assign(links.size(), "");
  if (id.has("com_box_m")) {
    MapReader boxes(id.map("com_box_m"), path, "arm.identify.com_box_m", &sources);
    for (const auto& kv : id.node("com_box_m")) {
      const std::string link = kv.first.Scalar();
      const auto it = std::find(links.begin(), links.end(), link);
      if (it == links.end()) {
        const std::string hint = closest_match(link, links);
        std::string all;
        for (const auto& l : links) all += (all.empty() ? "" : ", ") + l;
        throw InputError(where_of(path, kv.first), "'arm.identify.com_box_m." + link + "': no moving link of that name" +
                                                       (hint.empty() ? "" : " (did you mean '" + hint + "'?)") + "; links: " + all);
      }
      const size_t l = static_cast<size_t>(it - links.begin());
      MapReader b(boxes.map(link), path, "arm.identify.com_box_m." + link, &sources);
      const std::vector<double> lo = b.numbers("min", 3), hi = b.numbers("max", 3);
      b.finish();
      if (lo.size() != 3 || hi.size() != 3)
        throw InputError(b.where(), "'arm.identify.com_box_m." + link + "' should be {min: [x, y, z], max: [x, y, z]} (m)");
      identify::CenterOfMassBox& box = o.com_boxes[l];
      box.given = true;
      for (int a = 0; a < 3; ++a) {
        box.lo[a] = lo[static_cast<size_t>(a)], box.hi[a] = hi[static_cast<size_t>(a)];
        if (!(box.lo[a] < box.hi[a]))
          throw InputError(b.where("min"), "'arm.identify.com_box_m." + link + "': min " + format_double(box.lo[a]) +
                                               " should be < max " + format_double(box.hi[a]) + " on axis " + std::string(1, "xyz"[a]));
      }
      o.where[l] = b.where();
    }
    boxes.finish();
  } else {
    id.accept("com_box_m");
  }
  id.finish();
  return o;
}

}  // namespace jointdyn::io
