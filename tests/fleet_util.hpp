// tests/fleet_util.hpp: a generated fleet for the drift tests (issue 16): several motor types with a
// few joints each, one record per joint per "month", as a fleet's nightly test would record them:
// the same PRBS test program every month (identify::excitation), fresh sensor noise (seeded by joint
// and month), position from an encoder (counts per revolution) and current in ADC steps. No truth
// files: a fleet has none. Records are short (2001 samples) so a fleet fits in about a second.
#pragma once
#include <cmath>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "identify/excitation.hpp"
#include "io/text/text.hpp"
#include "model/joint.hpp"

namespace jointdyn::test {

struct FleetJoint {
  std::string id;    //!< "<type>_<k>", e.g. "m2_1"
  std::string type;  //!< motor type
  model::JointParams joint;
};

struct FleetSensors {
  double duration_s = 1.0;      //!< 2001 samples at dt_s
  double dt_s = 5e-4;
  double amplitude_V = 6.0;     //!< PRBS +-amplitude
  double prbs_bit_s = 0.02;
  int counts_per_rev = 2000;    //!< encoder resolution
  double position_noise_rad = 2e-3;  //!< analog noise before the encoder quantisation (~0.6 count)
  double current_noise_A = 0.05;     //!< analog noise before the ADC (a noisy current sensor)
  double adc_step_A = 0.02;          //!< current ADC resolution (e.g. +-40 A over 12 bits)
};

//! types x per_type joints: four motor types (paper joint I and three others), each joint a few
//! per cent off its type's nominal values (deterministic).
inline std::vector<FleetJoint> make_fleet(int types = 4, int per_type = 3) {
  struct Type {
    const char* name;
    double J, B, R, L, Kt;
  };
  const Type kinds[] = {{"m1", 0.001, 0.001, 2.5, 0.004, 0.1},
                        {"m2", 0.002, 0.003, 1.2, 0.002, 0.08},
                        {"m3", 0.0005, 0.0008, 4.0, 0.006, 0.12},
                        {"m4", 0.004, 0.005, 0.8, 0.0015, 0.15}};
  std::vector<FleetJoint> fleet;
  for (int t = 0; t < types && t < 4; ++t)
    for (int k = 0; k < per_type; ++k) {
      const double s = 1.0 + 0.03 * std::sin(1.7 * (3 * t + k) + 0.4);  // +-3 % per joint
      const Type& m = kinds[t];
      FleetJoint j;
      j.type = m.name;
      j.id = std::string(m.name) + "_" + std::to_string(k + 1);
      j.joint.name = j.id;
      j.joint.total_inertia_kg_m2 = m.J * s;
      j.joint.total_damping_Nms_per_rad = m.B / s;
      j.joint.resistance_ohm = m.R * (2.0 - s);
      j.joint.inductance_H = m.L;
      j.joint.torque_constant_Nm_per_A = m.Kt * s;
      j.joint.back_emf_V_s_per_rad = m.Kt * s;
      fleet.push_back(j);
    }
  return fleet;
}

//! DIR/<id>.csv of one joint in one month (time_s, voltage_V, position_rad, current_A): the same
//! PRBS every month, noise seeded by (joint index, month), encoder counts and ADC steps.
inline void write_fleet_record(const std::string& dir, const FleetJoint& j, unsigned joint_index, unsigned month,
                               const FleetSensors& s = {}) {
  identify::ExcitationOptions e;
  e.kind = identify::InputKind::Prbs;
  e.duration_s = s.duration_s;
  e.dt_s = s.dt_s;
  e.amplitude_V = s.amplitude_V;
  e.prbs_bit_s = s.prbs_bit_s;
  const std::vector<double> t = identify::time_grid(e.duration_s, e.dt_s);
  const std::vector<double> u = identify::excitation(t, e);
  identify::SensorOptions so;
  so.position_noise_rad = s.position_noise_rad;
  so.current_noise_A = s.current_noise_A;
  so.counts_per_rev = s.counts_per_rev;
  so.seed = 1000u * (month + 1u) + joint_index;
  const identify::Measurement m = identify::synthesize(j.joint, t, u, so);
  std::ofstream out(dir + "/" + j.id + ".csv");
  out << "time_s,voltage_V,position_rad,current_A\n";
  for (size_t k = 0; k < t.size(); ++k) {
    const double i_adc = s.adc_step_A * std::round(m.current_A[k] / s.adc_step_A);
    out << io::format_double(t[k]) << "," << io::format_double(u[k]) << "," << io::format_double(m.position_rad[k])
        << "," << io::format_double(i_adc) << "\n";
  }
}

//! A month of the whole fleet into DIR; damping_scale[id] multiplies that joint's B (a fault).
inline void write_fleet_month(const std::string& dir, const std::vector<FleetJoint>& fleet, unsigned month,
                              const std::map<std::string, double>& damping_scale = {}, const FleetSensors& s = {}) {
  for (size_t i = 0; i < fleet.size(); ++i) {
    FleetJoint j = fleet[i];
    const auto it = damping_scale.find(j.id);
    if (it != damping_scale.end()) j.joint.total_damping_Nms_per_rad *= it->second;
    write_fleet_record(dir, j, static_cast<unsigned>(i), month, s);
  }
}

}  // namespace jointdyn::test
