// jointdyn/model/transfer_function.hpp: rational G(s) = N(s)/D(s) e^(-s T) and the joint's
// transfer functions (paper eqs. 10 and 22).
#pragma once
#include "core/polynomial.hpp"
#include "model/joint.hpp"

namespace jointdyn::model {

struct TransferFunction {
  Poly num{1.0};       //!< N(s), descending powers of s
  Poly den{1.0};       //!< D(s), descending powers of s
  double delay_s = 0;  //!< dead time T [s]: G(s) = N(s)/D(s) e^(-s T)
};

//! V -> q [rad/V]: Kt / (s [(J s + B)(L s + R) + Kb Kt])  (eq. 22)
TransferFunction voltage_to_position(const Lumped<double>& m);
//! V -> q' [rad/s/V]: Kt / ((J s + B)(L s + R) + Kb Kt)
TransferFunction voltage_to_velocity(const Lumped<double>& m);
//! V -> i [A/V]: (J s + B) / ((J s + B)(L s + R) + Kb Kt)
TransferFunction voltage_to_current(const Lumped<double>& m);
//! Actuator alone, motor side (eq. 10): Kt / (s [(Jm s + Bm)(L s + R) + Ke Kt]).
TransferFunction actuator_only(const JointParams& p);

//! Number of poles at s = 0 (the system type).
int system_type(const TransferFunction& g);

}  // namespace jointdyn::model
