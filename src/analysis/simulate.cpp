// jointdyn/analysis/simulate.cpp
#include "analysis/simulate.hpp"

#include <cassert>

namespace jointdyn::analysis {

Trajectory simulate(const model::Lumped<double>& p, const std::vector<double>& t_s,
                    const std::vector<double>& voltage_V, const SimulateOptions& o) {
  assert(t_s.size() == voltage_V.size());
  const model::Vec3<double> x0(o.q0_rad, o.qd0_rad_s, o.i0_A);
  const auto st = simulate_zoh<double>(p, t_s, voltage_V, x0);
  Trajectory tr;
  tr.t_s = t_s;
  tr.voltage_V = voltage_V;
  tr.position_rad.reserve(t_s.size());
  tr.velocity_rad_s.reserve(t_s.size());
  tr.current_A.reserve(t_s.size());
  for (const auto& x : st.x) {
    tr.position_rad.push_back(x(0));
    tr.velocity_rad_s.push_back(x(1));
    tr.current_A.push_back(x(2));
  }
  return tr;
}

}  // namespace jointdyn::analysis
