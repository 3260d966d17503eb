// jointdyn/analysis/margins.cpp
#include "analysis/margins.hpp"

#include <algorithm>
#include <cmath>

#include "analysis/discrete.hpp"
#include "analysis/frequency_response.hpp"
#include "core/units.hpp"

namespace jointdyn::analysis {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

bool in_band(double w, const MarginOptions& o) { return w >= o.band_lo_rad_s && w <= o.band_hi_rad_s; }

struct MarginScratch {
  ImagAxisParts N, D;
  Poly x{1.0, 0.0}, n2, d2, gain, phase, t1, t2, t3;
};

// |P(jw)|^2 = E^2 + x O^2 as a polynomial in x = w^2: add(multiply(E, E), multiply(x,
// multiply(O, O))) in the scratch's storage.
void squared_magnitude_into(const ImagAxisParts& p, MarginScratch* w, Poly* out) {
  multiply_into(p.even, p.even, &w->t1);
  multiply_into(p.odd, p.odd, &w->t2);
  multiply_into(w->x, w->t2, &w->t3);
  add_into(w->t1, w->t3, out);
}

// Characteristic frequencies with the delay's 1/T; {1, 1} when there is none.
void char_freqs(const model::TransferFunction& g, double* lo, double* hi) {
  const FrequencySpan s = characteristic_frequencies(g, true);
  *lo = s.empty() ? 1.0 : s.lo_rad_s;
  *hi = s.empty() ? 1.0 : s.hi_rad_s;
}

// Phase crossings with a delay in [w_start, w_end]: zeros of Im G(jw) e^(-jwT) with Re < 0,
// bracketed on a grid fine enough that the phase moves by at most ~20 deg between samples; at most
// `limit` of them (the list of a long delay is endless).
void scan_delay_phase_crossings(const model::TransferFunction& g, double w_start, double w_end, int limit,
                                std::vector<GainMarginCrossing>* out) {
  if (!(w_end > w_start)) return;
  auto f = [&](double w) { return evaluate_at(g, w).imag(); };
  double w0 = w_start, f0 = f(w0);
  while (w0 < w_end && static_cast<int>(out->size()) < limit) {
    const double step = std::min(0.02 * w0, 0.35 / g.delay_s);
    const double w1 = std::min(w0 + step, w_end);
    const double f1 = f(w1);
    if (f0 != 0.0 && f1 != 0.0 && (f0 < 0.0) != (f1 < 0.0)) {
      double a = w0, b = w1, fa = f0;
      for (int it = 0; it < 200 && b - a > 1e-15 * b; ++it) {
        const double m = 0.5 * (a + b);
        const double fm = f(m);
        if ((fm < 0.0) == (fa < 0.0)) {
          a = m;
          fa = fm;
        } else {
          b = m;
        }
      }
      const double w = 0.5 * (a + b);
      const std::complex<double> G = evaluate_at(g, w);
      // Re < 0 is a -180 deg crossing; an infinite |G| (a pole on the axis) is not a crossing.
      if (G.real() < 0.0 && std::isfinite(std::abs(G)) && std::abs(G.imag()) <= 1e-6 * std::abs(G)) {
        const double gm = 1.0 / std::abs(G);
        out->push_back({w, gm, units::to_dB(gm)});
      }
    }
    w0 = w1;
    f0 = f1;
  }
}

// The phase crossings with a delay, from 1e-4 x the lowest to 100 x the highest characteristic
// frequency (or the highest gain crossing), at most o.max_delay_crossings. When that cap stops the
// scan, the crossings next to each gain crossing are added as well (a window of two phase periods,
// 2 x 2 pi / T, on either side): |G| falls through 1 there, so the gain margin closest to 0 dB is
// among them, and the reported GM is right although the list is not complete (it says so).
void delay_phase_crossings(const model::TransferFunction& g, const MarginOptions& o,
                           const std::vector<PhaseMarginCrossing>& gain_crossings,
                           std::vector<GainMarginCrossing>* out) {
  double clo, chi, extra_hi = 0.0;
  char_freqs(g, &clo, &chi);
  for (const auto& c : gain_crossings) extra_hi = std::max(extra_hi, c.w_rad_s);
  const double w_start = std::max(o.band_lo_rad_s, 1e-4 * clo);
  const double w_end = std::min(o.band_hi_rad_s, 100.0 * std::max(chi, extra_hi));
  scan_delay_phase_crossings(g, w_start, w_end, o.max_delay_crossings, out);
  if (static_cast<int>(out->size()) < o.max_delay_crossings) return;
  const double reach = 4.0 * M_PI / g.delay_s;
  const double scanned_to = out->empty() ? w_start : out->back().w_rad_s;
  for (const auto& c : gain_crossings) {
    const double lo = std::max({w_start, c.w_rad_s - reach, scanned_to * (1.0 + 1e-12)});
    const double hi = std::min(w_end, c.w_rad_s + reach);
    scan_delay_phase_crossings(g, lo, hi, static_cast<int>(out->size()) + 16, out);
  }
}
}  // namespace

void FrequencySpan::include(double w) {
  if (!(w > 0.0) || !std::isfinite(w)) return;
  lo_rad_s = std::min(lo_rad_s, w);
  hi_rad_s = std::max(hi_rad_s, w);
}

FrequencySpan characteristic_frequencies(const model::TransferFunction& g, bool include_delay) {
  FrequencySpan s;
  if (g.discrete()) {
    // The w-plane image's pole/zero moduli, mapped back to rad/s (at most pi/dt).
    const FrequencySpan v = characteristic_frequencies(w_plane(g), false);
    if (!v.empty()) {
      s.include(from_w_plane_frequency(v.lo_rad_s, g.dt_s));
      s.include(from_w_plane_frequency(v.hi_rad_s, g.dt_s));
    }
    return s;
  }
  for (const auto& z : roots(g.num)) s.include(std::abs(z));
  for (const auto& z : roots(g.den)) s.include(std::abs(z));
  if (include_delay && g.delay_s > 0.0) s.include(1.0 / g.delay_s);
  return s;
}

FrequencySpan default_frequency_range(const model::TransferFunction& g, double decades) {
  FrequencySpan s = characteristic_frequencies(g, false);
  const Margins m = stability_margins(g);
  s.include(m.wg_rad_s);
  s.include(m.wp_rad_s);
  if (s.empty()) s.lo_rad_s = s.hi_rad_s = 1.0;
  const double scale = std::pow(10.0, decades);
  FrequencySpan r{std::pow(10.0, std::floor(std::log10(s.lo_rad_s / scale))),
                  std::pow(10.0, std::ceil(std::log10(s.hi_rad_s * scale)))};
  if (g.discrete()) {  // a sampled loop ends at the Nyquist frequency
    r.hi_rad_s = nyquist_rad_s(g.dt_s);
    r.lo_rad_s = std::min(r.lo_rad_s, r.hi_rad_s / 1e3);
  }
  return r;
}

bool MarginOptions::IsValid(std::string* error) const {
  if (!(band_lo_rad_s >= 0.0) || !(band_hi_rad_s > band_lo_rad_s)) {
    if (error) *error = "band must satisfy 0 <= lo < hi";
    return false;
  }
  if (pade_order < 1 || pade_order > 20) {
    if (error) *error = "pade_order must be in [1, 20]";
    return false;
  }
  return true;
}

std::pair<Poly, Poly> pade(double T, int n) {
  // e^(-sT) ~ sum_k c_k (-sT)^k / sum_k c_k (sT)^k, c_k = (2n-k)! n! / ((2n)! k! (n-k)!)
  Poly num(static_cast<size_t>(n + 1)), den(static_cast<size_t>(n + 1));
  double c = 1.0;
  for (int k = 0; k <= n; ++k) {
    if (k > 0) c *= static_cast<double>(n - k + 1) / static_cast<double>(k * (2 * n - k + 1));
    const double tk = std::pow(T, k);
    num[static_cast<size_t>(n - k)] = c * tk * ((k % 2) ? -1.0 : 1.0);
    den[static_cast<size_t>(n - k)] = c * tk;
  }
  return {num, den};
}

bool closed_loop_stable(const model::TransferFunction& g, int pade_order, std::string* method) {
  if (g.discrete()) {
    // Roots of D + N inside |z| < 1: z = -1 is not a root and the w-plane image is Hurwitz.
    const Poly p = add(g.den, g.num);
    double sum = 0.0;
    for (double c : p) sum += std::abs(c);
    if (method) *method = "routh on the w-plane image of D(z) + N(z), z = (1+s)/(1-s)";
    if (std::abs(evaluate(p, -1.0)) <= 64.0 * 2.2e-16 * sum) return false;
    return is_hurwitz(w_plane_poly(p, degree(p)));
  }
  if (g.delay_s == 0.0) {
    if (method) *method = "routh(D+N)";
    return is_hurwitz(add(g.den, g.num));
  }
  const auto [pn, pd] = pade(g.delay_s, pade_order);
  if (method) *method = "routh(D q + N p), pade(" + std::to_string(pade_order) + ") for the delay";
  return is_hurwitz(add(multiply(g.den, pd), multiply(g.num, pn)));
}

void pick_reported_margins(Margins* m) {
  m->gm = kInf;
  m->gm_dB = kInf;
  m->wg_rad_s = std::numeric_limits<double>::quiet_NaN();
  m->pm_deg = kInf;
  m->wp_rad_s = std::numeric_limits<double>::quiet_NaN();
  for (const auto& c : m->phase_crossings)
    if (std::abs(c.gm_dB) < std::abs(m->gm_dB)) {
      m->gm = c.gm;
      m->gm_dB = c.gm_dB;
      m->wg_rad_s = c.w_rad_s;
    }
  for (const auto& c : m->gain_crossings)
    if (std::abs(c.pm_deg) < std::abs(m->pm_deg)) {
      m->pm_deg = c.pm_deg;
      m->wp_rad_s = c.w_rad_s;
    }
}

namespace {
GainMarginCrossing phase_crossing_at(double w, std::complex<double> G) {
  const double gm = 1.0 / std::abs(G);
  return {w, gm, units::to_dB(gm)};
}
PhaseMarginCrossing gain_crossing_at(double w, std::complex<double> G) {
  return {w, units::wrap180(180.0 + std::arg(G) * units::kDegPerRad)};
}
bool by_w_gain(const PhaseMarginCrossing& a, const PhaseMarginCrossing& b) { return a.w_rad_s < b.w_rad_s; }
bool by_w_phase(const GainMarginCrossing& a, const GainMarginCrossing& b) { return a.w_rad_s < b.w_rad_s; }

// Discrete G(z): the continuous margins of the w-plane image, frequencies mapped back, plus the
// Nyquist frequency (z = -1) where G is real.
Margins discrete_margins(const model::TransferFunction& g, const MarginOptions& o) {
  const double dt = g.dt_s, wn = nyquist_rad_s(dt);
  MarginOptions ow = o;
  ow.band_lo_rad_s = w_plane_frequency(std::min(o.band_lo_rad_s, wn), dt);
  ow.band_hi_rad_s = w_plane_frequency(o.band_hi_rad_s, dt);
  Margins m = stability_margins(w_plane(g), ow);
  for (auto& c : m.phase_crossings) c.w_rad_s = from_w_plane_frequency(c.w_rad_s, dt);
  for (auto& c : m.gain_crossings) c.w_rad_s = from_w_plane_frequency(c.w_rad_s, dt);
  const double dn = evaluate(g.den, -1.0);
  if (dn != 0.0 && in_band(wn, o)) {
    const std::complex<double> G(evaluate(g.num, -1.0) / dn, 0.0);
    if (G.real() < 0.0) {
      m.phase_crossings.push_back(phase_crossing_at(wn, G));
      // |G| = 1 at every w: the Nyquist point is a gain crossing too (a touch there is not).
      if (m.unit_gain_everywhere) m.gain_crossings.push_back(gain_crossing_at(wn, G));
    }
  }
  pick_reported_margins(&m);
  m.closed_loop_stable = closed_loop_stable(g, o.pade_order, &m.stability_method);
  return m;
}
}  // namespace

Margins stability_margins(const model::TransferFunction& g, const MarginOptions& o) {
  if (g.discrete()) return discrete_margins(g, o);
  Margins m;
  // The polynomials below live in per-thread scratch whose storage is reused from call to call:
  // a sweep evaluates this 10 000 times, and allocating them was a third of its time.
  thread_local MarginScratch w;
  imag_axis_parts_into(g.num, &w.N);
  imag_axis_parts_into(g.den, &w.D);
  const ImagAxisParts& N = w.N;
  const ImagAxisParts& D = w.D;

  // Gain crossings: |N|^2 - |D|^2 = En^2 + x On^2 - Ed^2 - x Od^2 = 0, at w > 0 only: |G(0)| = 1
  // is a touch, not a crossing (G(0) is real, no phase change moves it; python-control: w > 0).
  squared_magnitude_into(N, &w, &w.n2);
  squared_magnitude_into(D, &w, &w.d2);
  scale_into(w.d2, -1.0, &w.t1);
  add_into(w.n2, w.t1, &w.gain);
  const Poly& gain_poly = w.gain;
  m.unit_gain_everywhere = degree(gain_poly) < 0;
  auto add_gain_crossing = [&](double w) {
    if (in_band(w, o)) m.gain_crossings.push_back(gain_crossing_at(w, evaluate_at(g, w)));
  };
  if (degree(gain_poly) > 0)
    for (double r : real_roots(gain_poly, 0.0, kInf)) add_gain_crossing(std::sqrt(r));

  // Phase crossings (G real and negative), w = 0 included where G(0) is finite.
  auto add_phase_crossing = [&](double w, std::complex<double> G) {
    if (in_band(w, o) && G.real() < 0.0 && std::isfinite(std::abs(G)))
      m.phase_crossings.push_back(phase_crossing_at(w, G));
  };
  const double d0 = evaluate(g.den, 0.0);
  if (d0 != 0.0) add_phase_crossing(0.0, {evaluate(g.num, 0.0) / d0, 0.0});
  if (g.delay_s == 0.0) {
    // Im N conj D = w (On Ed - En Od) = 0.
    multiply_into(N.odd, D.even, &w.t1);
    multiply_into(N.even, D.odd, &w.t2);
    scale_into(w.t2, -1.0, &w.t3);
    add_into(w.t1, w.t3, &w.phase);
    const Poly& phase_poly = w.phase;
    if (degree(phase_poly) > 0) {
      for (double r : real_roots(phase_poly, 0.0, kInf)) {
        const double w = std::sqrt(r);
        add_phase_crossing(w, evaluate_at(g, w));
      }
    } else if (degree(phase_poly) < 0) {
      // G(jw) real at every w (e.g. K/s^2): every w with G < 0 is a phase crossing; the GM closest
      // to 0 dB on such a stretch is where |G| = 1 (GM = 1, 0 dB), i.e. at its gain crossings.
      for (const auto& c : m.gain_crossings) add_phase_crossing(c.w_rad_s, evaluate_at(g, c.w_rad_s));
    }
  } else {
    std::vector<GainMarginCrossing> found;
    delay_phase_crossings(g, o, m.gain_crossings, &found);
    for (const auto& c : found)
      if (c.w_rad_s > 0.0) m.phase_crossings.push_back(c);
  }
  // |G(jw)| = 1 at every w (a unit all-pass, e.g. a pure delay): every w is a gain crossing; the
  // smallest |PM| (0) is at the phase crossings, which are listed as gain crossings too.
  if (m.unit_gain_everywhere)
    for (const auto& c : m.phase_crossings)
      if (c.w_rad_s > 0.0) add_gain_crossing(c.w_rad_s);
  std::sort(m.phase_crossings.begin(), m.phase_crossings.end(), by_w_phase);
  std::sort(m.gain_crossings.begin(), m.gain_crossings.end(), by_w_gain);
  pick_reported_margins(&m);
  m.closed_loop_stable = closed_loop_stable(g, o.pade_order, &m.stability_method);
  return m;
}

}  // namespace jointdyn::analysis
