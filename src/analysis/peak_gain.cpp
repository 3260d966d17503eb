// jointdyn/analysis/peak_gain.cpp
#include "analysis/peak_gain.hpp"

#include <algorithm>
#include <cmath>
#include <charconv>
#include <string>

#include "analysis/discrete.hpp"
#include "analysis/frequency_response.hpp"
#include "core/units.hpp"

namespace jointdyn::analysis {

const char* to_string(PeakDefinition d) {
  switch (d) {
    case PeakDefinition::Paper: return "paper";
    case PeakDefinition::Kv: return "kv";
    case PeakDefinition::Band: return "band";
  }
  return "?";
}

bool parse_peak_definition(const std::string& s, PeakDefinition* out) {
  if (s == "paper") *out = PeakDefinition::Paper;
  else if (s == "kv") *out = PeakDefinition::Kv;
  else if (s == "band") *out = PeakDefinition::Band;
  else return false;
  return true;
}

bool PeakOptions::IsValid(std::string* error) const {
  if (!(w_lo_rad_s > 0.0) || !std::isfinite(w_lo_rad_s)) {
    if (error) *error = "peak w_lo must be a finite frequency > 0";
    return false;
  }
  if (definition == PeakDefinition::Band && !(w_hi_rad_s > w_lo_rad_s && std::isfinite(w_hi_rad_s))) {
    if (error) *error = "peak band needs w_lo < w_hi < inf";
    return false;
  }
  return true;
}

namespace {
// %g of x (std::to_chars' general format at precision 6 is printf's "%.6g", without its cost:
// snprintf was a tenth of a sweep row).
std::string g6(double x) {
  char b[32];
  const auto r = std::to_chars(b, b + sizeof b, x, std::chars_format::general, 6);
  return std::string(b, r.ptr);
}

// Divide p by (z - 1) (synthetic division; the remainder is dropped).
Poly deflate_at_one(const Poly& p) {
  Poly q(p.size() > 1 ? p.size() - 1 : 1, 0.0);
  double acc = 0.0;
  for (size_t i = 0; i + 1 < p.size(); ++i) q[i] = acc = acc + p[i];
  return q;
}
}  // namespace

double velocity_constant(const model::TransferFunction& g) {
  const int type = model::system_type(g);
  if (type <= 0) return 0.0;
  if (type >= 2) return std::numeric_limits<double>::infinity();
  if (g.discrete()) {
    // Kv = lim_{z -> 1} (z - 1) / (z dt) G(z): strip the poles (and zeros) at z = 1.
    Poly n = trim(g.num), d = trim(g.den);
    auto sum_abs = [](const Poly& p) {
      double a = 0.0;
      for (double c : p) a += std::abs(c);
      return a;
    };
    while (degree(n) > 0 && std::abs(evaluate(n, 1.0)) <= 1e-12 * sum_abs(n)) {
      n = deflate_at_one(n);
      d = deflate_at_one(d);
    }
    d = deflate_at_one(d);
    return std::abs(evaluate(n, 1.0) / evaluate(d, 1.0)) / g.dt_s;
  }
  // s G(s) at 0: strip one integrator from D (and the common zero factors).
  Poly n = trim(g.num), d = trim(g.den);
  while (n.size() > 1 && n.back() == 0.0 && d.back() == 0.0) {
    n.pop_back();
    d.pop_back();
  }
  d.pop_back();  // divide D by s
  return std::abs(evaluate(n, 0.0) / evaluate(d, 0.0));
}

PeakGain peak_gain(const model::TransferFunction& g, const PeakOptions& o) {
  PeakGain p;
  p.definition = to_string(o.definition);
  switch (o.definition) {
    case PeakDefinition::Paper: {
      p.w_rad_s = o.w_lo_rad_s;
      p.value_dB = units::to_dB(std::abs(evaluate_at(g, o.w_lo_rad_s)));
      if (g.discrete() && model::system_type(g) > 0) {
        // Near z = 1, D(z) loses its digits to the rounding of D(1) = 0: divide the poles at z = 1
        // out first; |e^(j th) - 1| = 2 sin(th/2) exactly.
        Poly d = trim(g.den);
        const int k = model::system_type(g);
        for (int i = 0; i < k; ++i) d = deflate_at_one(d);
        const double th = o.w_lo_rad_s * g.dt_s;
        const std::complex<double> z = std::polar(1.0, th);
        const double mag = std::abs(evaluate(g.num, z) / evaluate(d, z)) / std::pow(2.0 * std::sin(0.5 * th), k);
        p.value_dB = units::to_dB(mag);
      }
      p.description = "20 log10 |G(jw)| at w = " + g6(o.w_lo_rad_s) + " rad/s (the paper's peak gain)";
      break;
    }
    case PeakDefinition::Kv: {
      p.value_dB = units::to_dB(velocity_constant(g));
      p.description = "20 log10 Kv, Kv = lim s G(s) as s -> 0 (velocity constant, 1/s)";
      break;
    }
    case PeakDefinition::Band: {
      if (g.discrete()) {  // the w-plane image over the mapped band, w mapped back
        PeakOptions ow = o;
        ow.w_lo_rad_s = w_plane_frequency(o.w_lo_rad_s, g.dt_s);
        ow.w_hi_rad_s = w_plane_frequency(std::min(o.w_hi_rad_s, 0.999999 * nyquist_rad_s(g.dt_s)), g.dt_s);
        const PeakGain pw = peak_gain(w_plane(g), ow);
        p.value_dB = pw.value_dB;
        p.w_rad_s = from_w_plane_frequency(pw.w_rad_s, g.dt_s);
        p.description = "max 20 log10 |G(e^jw dt)| over w in [" + g6(o.w_lo_rad_s) + ", " +
                        g6(std::min(o.w_hi_rad_s, nyquist_rad_s(g.dt_s))) + "] rad/s";
        break;
      }
      // Stationary points of |N|^2/|D|^2 in x = w^2: (|N|^2)' |D|^2 - |N|^2 (|D|^2)' = 0.
      const ImagAxisParts N = imag_axis_parts(g.num), D = imag_axis_parts(g.den);
      const Poly x{1.0, 0.0};
      const Poly n2 = add(multiply(N.even, N.even), multiply(x, multiply(N.odd, N.odd)));
      const Poly d2 = add(multiply(D.even, D.even), multiply(x, multiply(D.odd, D.odd)));
      const Poly stat = add(multiply(derivative(n2), d2), scale(multiply(n2, derivative(d2)), -1.0));
      std::vector<double> cand{o.w_lo_rad_s, o.w_hi_rad_s};
      for (double r : real_roots(stat, o.w_lo_rad_s * o.w_lo_rad_s, o.w_hi_rad_s * o.w_hi_rad_s))
        cand.push_back(std::sqrt(r));
      p.value_dB = -std::numeric_limits<double>::infinity();
      for (double w : cand) {
        const double v = units::to_dB(std::abs(evaluate_at(g, w)));
        if (v > p.value_dB) {
          p.value_dB = v;
          p.w_rad_s = w;
        }
      }
      p.description = "max 20 log10 |G(jw)| over w in [" + g6(o.w_lo_rad_s) + ", " + g6(o.w_hi_rad_s) + "] rad/s";
      break;
    }
  }
  return p;
}

}  // namespace jointdyn::analysis
