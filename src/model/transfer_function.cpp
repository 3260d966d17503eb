// jointdyn/model/transfer_function.cpp
#include "model/transfer_function.hpp"

namespace jointdyn::model {
namespace {
// (J s + B)(L s + R) + Kb Kt = J L s^2 + (J R + B L) s + (B R + Kb Kt)
Poly velocity_den(const Lumped<double>& m) {
  return {m.J * m.L, m.J * m.R + m.B * m.L, m.B * m.R + m.Kb * m.Kt};
}
}  // namespace

TransferFunction voltage_to_position(const Lumped<double>& m) {
  return {{m.Kt}, multiply(velocity_den(m), {1.0, 0.0}), 0.0};
}
TransferFunction voltage_to_velocity(const Lumped<double>& m) { return {{m.Kt}, velocity_den(m), 0.0}; }
TransferFunction voltage_to_current(const Lumped<double>& m) { return {{m.J, m.B}, velocity_den(m), 0.0}; }

TransferFunction actuator_only(const JointParams& p) {
  Lumped<double> m{p.motor_inertia_kg_m2, p.motor_damping_Nms_per_rad, p.resistance_ohm,
                   p.inductance_H,        p.torque_constant_Nm_per_A,  p.back_emf_V_s_per_rad};
  return voltage_to_position(m);
}

int system_type(const TransferFunction& g) {
  const Poly d = trim(g.den);
  int k = 0;
  while (k + 1 < static_cast<int>(d.size()) && d[d.size() - 1 - static_cast<size_t>(k)] == 0.0) ++k;
  // Zeros at the origin in N cancel integrators.
  const Poly n = trim(g.num);
  int z = 0;
  while (z + 1 < static_cast<int>(n.size()) && n[n.size() - 1 - static_cast<size_t>(z)] == 0.0) ++z;
  return k - z;
}

}  // namespace jointdyn::model
