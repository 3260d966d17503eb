// jointdyn/model/arm.cpp: rod inertias by the parallel-axis theorem.
#include "model/arm.hpp"

#include <algorithm>
#include <cmath>

namespace jointdyn::model {
namespace {
double com(const ArmLink& l) { return std::isnan(l.com_m) ? 0.5 * l.length_m : l.com_m; }
double icom(const ArmLink& l) {
  return std::isnan(l.inertia_com_kg_m2) ? l.mass_kg * l.length_m * l.length_m / 12.0 : l.inertia_com_kg_m2;
}
// A uniform thin rod from horizontal radius xa to xb about the vertical axis:
// integral of x^2 dm = m (xa^2 + xa xb + xb^2) / 3.
double rod_about_vertical(double m, double xa, double xb) { return m * (xa * xa + xa * xb + xb * xb) / 3.0; }
}  // namespace

double link_inertia_kg_m2(const Arm& arm, int joint, double q1, double q2) {
  const ArmLink& a = arm.upper;
  const ArmLink& b = arm.fore;
  const double L1 = a.length_m, L2 = b.length_m;
  switch (joint) {
    case 0: {  // base yaw: horizontal projections of both links (thin rods) and the payload
      const double x1 = L1 * std::cos(q1);
      const double x2 = x1 + L2 * std::cos(q1 + q2);
      return rod_about_vertical(a.mass_kg, 0.0, x1) + rod_about_vertical(b.mass_kg, x1, x2) +
             arm.payload_kg * x2 * x2;
    }
    case 1: {  // shoulder pitch: link 1 about its end, link 2 and payload by parallel axis
      const double c1 = com(a), c2 = com(b);
      const double i1 = icom(a) + a.mass_kg * c1 * c1;
      const double d2sq = L1 * L1 + c2 * c2 + 2.0 * L1 * c2 * std::cos(q2);
      const double tipsq = L1 * L1 + L2 * L2 + 2.0 * L1 * L2 * std::cos(q2);
      return i1 + icom(b) + b.mass_kg * d2sq + arm.payload_kg * tipsq;
    }
    case 2: {  // elbow pitch: link 2 about its end, payload at the tip
      const double c2 = com(b);
      return icom(b) + b.mass_kg * c2 * c2 + arm.payload_kg * L2 * L2;
    }
    default:
      return std::numeric_limits<double>::quiet_NaN();
  }
}

std::array<JointParams, 3> arm_joints(const Arm& arm) {
  std::array<JointParams, 3> out;
  const ArmJoint& sh = arm.joints[1];
  const ArmJoint& el = arm.joints[2];
  for (int k = 0; k < 3; ++k) {
    out[static_cast<size_t>(k)] = arm.joints[static_cast<size_t>(k)].motor;
    if (arm.joints[static_cast<size_t>(k)].link_inertia_given) continue;
    double J = link_inertia_kg_m2(arm, k, sh.nominal_rad, el.nominal_rad);
    if (arm.pose == ArmPose::WorstCase) {
      // Grid over the outboard joints' ranges (361 points each); inertia is smooth in the angles.
      constexpr int kGrid = 361;
      J = 0.0;
      for (int i = 0; i < kGrid; ++i) {
        const double q1 = (k == 0) ? sh.min_rad + (sh.max_rad - sh.min_rad) * i / (kGrid - 1) : sh.nominal_rad;
        for (int j = 0; j < kGrid; ++j) {
          const double q2 = el.min_rad + (el.max_rad - el.min_rad) * j / (kGrid - 1);
          J = std::max(J, link_inertia_kg_m2(arm, k, q1, q2));
          if (k == 2) break;
        }
        if (k != 0) break;
      }
      // The cos(q2) = 1 extreme lies at q2 = 0 when the range contains it; include it exactly.
      if (k != 2 && el.min_rad <= 0.0 && el.max_rad >= 0.0) {
        const double q1 = (k == 0 && sh.min_rad <= 0.0 && sh.max_rad >= 0.0) ? 0.0 : sh.nominal_rad;
        J = std::max(J, link_inertia_kg_m2(arm, k, q1, 0.0));
      }
    }
    out[static_cast<size_t>(k)].link_inertia_kg_m2 = J;
  }
  return out;
}

}  // namespace jointdyn::model
