// jointdyn/identify/excitation.cpp
#include "identify/excitation.hpp"

#include <algorithm>

#include <cmath>
#include <random>

#include "analysis/simulate.hpp"

namespace jointdyn::identify {

const char* to_string(InputKind k) {
  switch (k) {
    case InputKind::Step: return "step";
    case InputKind::Prbs: return "prbs";
    case InputKind::Chirp: return "chirp";
  }
  return "?";
}
bool parse_input_kind(const std::string& word, InputKind* out) {
  for (InputKind k : {InputKind::Step, InputKind::Prbs, InputKind::Chirp})
    if (word == to_string(k)) return *out = k, true;
  return false;
}

bool ExcitationOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!(dt_s > 0 && std::isfinite(dt_s))) return fail("dt should be > 0");
  if (!(duration_s > dt_s && std::isfinite(duration_s))) return fail("duration should be > dt");
  if (duration_s / dt_s > 5e7) return fail("duration/dt gives more than 5e7 samples");
  if (!std::isfinite(amplitude_V) || !std::isfinite(offset_V)) return fail("amplitude and offset should be finite");
  if (kind == InputKind::Prbs && !(prbs_bit_s >= dt_s)) return fail("PRBS bit duration should be >= dt");
  if (kind == InputKind::Prbs && (prbs_order < 2 || prbs_order > 16)) return fail("PRBS order should be in 2..16");
  if (kind == InputKind::Chirp && !(chirp_f0_hz > 0 && chirp_f1_hz > chirp_f0_hz))
    return fail("chirp needs 0 < f0 < f1");
  return true;
}

std::vector<double> time_grid(double duration_s, double dt_s) {
  const size_t n = static_cast<size_t>(std::floor(duration_s / dt_s + 1e-9)) + 1;
  std::vector<double> t(n);
  for (size_t k = 0; k < n; ++k) t[k] = static_cast<double>(k) * dt_s;
  return t;
}

namespace {
// Tap masks of maximal-length Galois LFSRs (x^n + ... + 1; bit i-1 set for the term x^i), used
// as: out = state & 1; state >>= 1; if (out) state ^= taps. (They were once fed to a Fibonacci
// parity update instead, which drops the shifted-out bit: the register fell to zero within a few
// bits and the "PRBS" was a single step. tests/identify_excitation_test.cpp checks the period.)
unsigned taps_for(int order) {
  static const unsigned taps[17] = {0, 0, 0x3, 0x6, 0xC, 0x14, 0x30, 0x60, 0xB8, 0x110, 0x240,
                                    0x500, 0xE08, 0x1C80, 0x3802, 0x6000, 0xD008};
  return taps[order];
}
}  // namespace

std::vector<double> excitation(const std::vector<double>& t, const ExcitationOptions& o) {
  std::vector<double> u(t.size(), o.offset_V);
  switch (o.kind) {
    case InputKind::Step:
      for (size_t k = 0; k < t.size(); ++k)
        if (t[k] >= o.step_time_s - 1e-12) u[k] += o.amplitude_V;
      break;
    case InputKind::Prbs: {
      unsigned state = 1;
      const unsigned taps = taps_for(o.prbs_order);
      long bit_index = -1;
      int bit = 1;
      for (size_t k = 0; k < t.size(); ++k) {
        const long b = static_cast<long>(std::floor(t[k] / o.prbs_bit_s + 1e-9));
        while (bit_index < b) {
          bit = static_cast<int>(state & 1u);
          state >>= 1;
          if (bit) state ^= taps;
          ++bit_index;
        }
        u[k] += bit ? o.amplitude_V : -o.amplitude_V;
      }
      break;
    }
    case InputKind::Chirp: {
      const double T = t.empty() ? 1.0 : std::max(t.back(), 1e-12);
      for (size_t k = 0; k < t.size(); ++k) {
        const double ph = 2 * M_PI * (o.chirp_f0_hz * t[k] + 0.5 * (o.chirp_f1_hz - o.chirp_f0_hz) / T * t[k] * t[k]);
        u[k] += o.amplitude_V * std::sin(ph);
      }
      break;
    }
  }
  return u;
}

namespace {
//! SensorOptions::spikes into the written channels of m.
void add_spikes(const SensorOptions& s, Measurement* m) {
  struct Ch {
    std::vector<double>* y;
    double size;
  };
  std::vector<Ch> chs;
  auto add = [&](std::vector<double>& y, double noise, double step) {
    if (y.empty()) return;
    const auto [lo, hi] = std::minmax_element(y.begin(), y.end());
    const double unit = noise > 0 ? noise : step > 0 ? step : 1e-3 * (*hi - *lo);
    chs.push_back({&y, s.spike_sigmas * unit});
  };
  add(m->position_rad, s.position_noise_rad, s.counts_per_rev > 0 ? 2 * M_PI / s.counts_per_rev : 0.0);
  add(m->velocity_rad_s, s.velocity_noise_rad_s, 0.0);
  add(m->current_A, s.current_noise_A, 0.0);
  if (chs.empty() || m->size() < 2) return;
  std::mt19937_64 rng(s.seed ^ 0x5b1cedULL);
  std::uniform_int_distribution<size_t> at(1, m->size() - 1);
  std::uniform_int_distribution<size_t> which(0, chs.size() - 1);
  std::vector<size_t> used;
  for (int k = 0; k < s.spikes && used.size() + 1 < m->size(); ++k) {
    size_t i = at(rng);
    while (std::find(used.begin(), used.end(), i) != used.end()) i = at(rng);
    used.push_back(i);
    const Ch& c = chs[which(rng)];
    (*c.y)[i] += (rng() & 1u) ? c.size : -c.size;
  }
}
}  // namespace

Measurement synthesize(const model::JointParams& joint, const std::vector<double>& t,
                       const std::vector<double>& V, const SensorOptions& s, const analysis::SimulateOptions& plant) {
  const auto tr = analysis::simulate(model::lump(joint), t, V, plant);
  Measurement m;
  m.source = "synthetic";
  m.t_s = t;
  m.voltage_V = V;
  std::mt19937_64 rng(s.seed);
  std::normal_distribution<double> g(0.0, 1.0);
  if (s.position) {
    m.position_rad = tr.position_rad;
    for (double& v : m.position_rad) {
      v += s.position_noise_rad * g(rng);
      if (s.counts_per_rev > 0) {
        const double q = 2 * M_PI / s.counts_per_rev;
        v = std::round(v / q) * q;
      }
    }
  }
  if (s.velocity) {
    m.velocity_rad_s = tr.velocity_rad_s;
    for (double& v : m.velocity_rad_s) v += s.velocity_noise_rad_s * g(rng);
  }
  if (s.current) {
    m.current_A = tr.current_A;
    for (double& v : m.current_A) v += s.current_noise_A * g(rng);
  }
  if (s.spikes > 0) add_spikes(s, &m);
  return m;
}

}  // namespace jointdyn::identify
