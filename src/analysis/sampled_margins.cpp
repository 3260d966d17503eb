// jointdyn/analysis/sampled_margins.cpp
#include "analysis/sampled_margins.hpp"

#include <cassert>
#include <cmath>

#include "core/units.hpp"

namespace jointdyn::analysis {

Margins sampled_margins(const std::vector<double>& w, const std::vector<double>& mag, const std::vector<double>& ph) {
  assert(w.size() == mag.size() && w.size() == ph.size());
  Margins m;
  m.stability_method = "not decided from sampled data";
  for (size_t k = 0; k + 1 < w.size(); ++k) {
    const double l0 = std::log(w[k]), l1 = std::log(w[k + 1]);
    // Gain crossing: mag_dB changes sign.
    if ((mag[k] < 0.0) != (mag[k + 1] < 0.0)) {
      const double t = mag[k] / (mag[k] - mag[k + 1]);
      const double wc = std::exp(l0 + t * (l1 - l0));
      const double p = ph[k] + t * (ph[k + 1] - ph[k]);
      m.gain_crossings.push_back({wc, units::wrap180(180.0 + p)});
    }
    // Phase crossing: phase passes an odd multiple of 180 deg.
    const double a = (ph[k] + 180.0) / 360.0, b = (ph[k + 1] + 180.0) / 360.0;
    if (std::floor(a) != std::floor(b)) {
      const double target = 360.0 * std::max(std::floor(a), std::floor(b)) - 180.0;
      const double t = (target - ph[k]) / (ph[k + 1] - ph[k]);
      const double wc = std::exp(l0 + t * (l1 - l0));
      const double gm_dB = -(mag[k] + t * (mag[k + 1] - mag[k]));
      m.phase_crossings.push_back({wc, units::from_dB(gm_dB), gm_dB});
    }
  }
  for (const auto& c : m.phase_crossings)
    if (std::abs(c.gm_dB) < std::abs(m.gm_dB)) m.gm = c.gm, m.gm_dB = c.gm_dB, m.wg_rad_s = c.w_rad_s;
  for (const auto& c : m.gain_crossings)
    if (std::abs(c.pm_deg) < std::abs(m.pm_deg)) m.pm_deg = c.pm_deg, m.wp_rad_s = c.w_rad_s;
  return m;
}

}  // namespace jointdyn::analysis
