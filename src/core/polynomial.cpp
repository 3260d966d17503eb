// jointdyn/core/polynomial.cpp: real-root isolation by monotone pieces, companion roots, Routh.
#include "core/polynomial.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

#include <Eigen/Dense>
#include <unsupported/Eigen/Polynomials>

namespace jointdyn {
namespace {
constexpr double kEps = std::numeric_limits<double>::epsilon();

// The helpers below read n coefficients c[0..n) in descending powers, as Poly stores them, so
// the root finder can walk a table of derivatives without copying each into a vector.

// Sum |a_i x^i|: the scale of the rounding error in evaluate(p, x).
double magnitude_sum(const double* c, size_t n, double x) {
  double s = 0.0;
  const double ax = std::abs(x);
  for (size_t i = 0; i < n; ++i) s = s * ax + std::abs(c[i]);
  return s;
}

double evaluate_n(const double* c, size_t n, double x) {
  double f = 0.0;
  for (size_t i = 0; i < n; ++i) f = f * x + c[i];
  return f;
}

// Value and derivative by Horner.
void eval_with_derivative(const double* c, size_t n, double x, double* v, double* dv) {
  double f = 0.0, df = 0.0;
  for (size_t i = 0; i < n; ++i) {
    df = df * x + f;
    f = f * x + c[i];
  }
  *v = f;
  *dv = df;
}

// Midpoint used by bisection: geometric when the bracket spans many orders of magnitude on
// one side of zero, so that roots near 1e-5 inside [0, 1e9] are reached in few steps.
double split_point(double a, double b) {
  if (a >= 0.0 && b > 0.0 && a < b / 16.0) return a > 0.0 ? std::sqrt(a * b) : b / 1024.0;
  if (b <= 0.0 && a < 0.0 && b > a / 16.0) return b < 0.0 ? -std::sqrt(a * b) : a / 1024.0;
  return 0.5 * (a + b);
}

// One root in [a, b] given fa * fb < 0: safeguarded Newton with bisection fallback.
double solve_bracketed(const double* c, size_t n, double a, double b, double fa) {
  double x = split_point(a, b);
  for (int it = 0; it < 400; ++it) {
    double f, df;
    eval_with_derivative(c, n, x, &f, &df);
    if (f == 0.0) return x;
    if ((f < 0.0) == (fa < 0.0)) {
      a = x;
      fa = f;
    } else {
      b = x;
    }
    if (b - a <= 2.0 * kEps * std::max(std::abs(a), std::abs(b))) break;
    double xn = (df != 0.0) ? x - f / df : a - 1.0;
    // Accept Newton only when it stays strictly inside the bracket.
    x = (xn > a && xn < b) ? xn : split_point(a, b);
  }
  return x;
}

// The distinct roots in (lo, hi) of the polynomial c[0..d] of degree d >= 1 (c[0] != 0).
// The roots of p^(k+1) split (lo, hi) into pieces on which p^(k) is monotone; the derivatives
// are tabulated once and walked from the linear one up, with one scratch block for all levels
// (the recursive form allocated four vectors per level: a fifth of a sweep row's time).
std::vector<double> roots_in(const double* c, int d, double lo, double hi) {
  if (d <= 0 || !(lo < hi)) return {};
  if (d == 1) {
    const double r = -c[1] / c[0];
    return (r > lo && r < hi) ? std::vector<double>{r} : std::vector<double>{};
  }
  const size_t n = static_cast<size_t>(d) + 1;
  // Table: p^(k) at offset off(k) = k (2n - k + 1) / 2, n - k coefficients (k = 0 .. d - 1);
  // then the roots of the level below (crit), of this level (found), the piece ends and values.
  auto off = [n](size_t k) { return k * (2 * n - k + 1) / 2; };
  const size_t table = off(static_cast<size_t>(d));
  std::vector<double> buf(table + 4 * (n + 1));
  std::copy(c, c + n, buf.begin());
  for (size_t k = 1; k < static_cast<size_t>(d); ++k) {  // derivative: a_i (n - k - i) ...
    const double* prev = buf.data() + off(k - 1);
    double* cur = buf.data() + off(k);
    const size_t m = n - k;  // coefficients of p^(k)
    for (size_t i = 0; i < m; ++i) cur[i] = prev[i] * static_cast<double>(m - i);
  }
  double* crit = buf.data() + table;
  double* found = crit + (n + 1);
  double* br = found + (n + 1);
  double* fv = br + (n + 1);
  size_t nc = 0;
  {  // the linear derivative p^(d-1)
    const double* l = buf.data() + off(static_cast<size_t>(d) - 1);
    const double r = -l[1] / l[0];
    if (r > lo && r < hi) crit[nc++] = r;
  }
  for (int k = d - 2; k >= 0; --k) {
    const double* pk = buf.data() + off(static_cast<size_t>(k));
    const size_t m = n - static_cast<size_t>(k);
    size_t nb = 0;
    br[nb++] = lo;
    for (size_t i = 0; i < nc; ++i) br[nb++] = crit[i];
    br[nb++] = hi;
    for (size_t i = 0; i < nb; ++i) fv[i] = evaluate_n(pk, m, br[i]);
    size_t nf = 0;
    for (size_t i = 0; i + 1 < nb; ++i) {
      // A critical point that is itself a root: a root of even multiplicity (or a tangency).
      if (i > 0 && std::abs(fv[i]) <= 64.0 * kEps * magnitude_sum(pk, m, br[i])) {
        found[nf++] = br[i];
        continue;
      }
      const double fa = fv[i], fb = fv[i + 1];
      if (fa == 0.0 || fb == 0.0) continue;  // endpoints: handled as critical roots or excluded
      if ((fa < 0.0) != (fb < 0.0)) found[nf++] = solve_bracketed(pk, m, br[i], br[i + 1], fa);
    }
    std::sort(found, found + nf);
    nf = static_cast<size_t>(std::unique(found, found + nf) - found);
    std::swap(crit, found);
    nc = nf;
  }
  return std::vector<double>(crit, crit + nc);
}
}  // namespace

int degree(const Poly& p) {
  for (size_t i = 0; i < p.size(); ++i)
    if (p[i] != 0.0) return static_cast<int>(p.size() - 1 - i);
  return -1;
}

Poly trim(const Poly& p) {
  size_t i = 0;
  while (i + 1 < p.size() && p[i] == 0.0) ++i;
  if (p.empty()) return {0.0};
  return Poly(p.begin() + static_cast<std::ptrdiff_t>(i), p.end());
}

double evaluate(const Poly& p, double x) {
  double f = 0.0;
  for (double c : p) f = f * x + c;
  return f;
}

std::complex<double> evaluate(const Poly& p, std::complex<double> x) {
  std::complex<double> f = 0.0;
  for (double c : p) f = f * x + c;
  return f;
}

void multiply_into(const Poly& a, const Poly& b, Poly* out) {
  if (a.empty() || b.empty()) {
    out->assign(1, 0.0);
    return;
  }
  out->assign(a.size() + b.size() - 1, 0.0);
  Poly& r = *out;
  for (size_t i = 0; i < a.size(); ++i)
    for (size_t j = 0; j < b.size(); ++j) r[i + j] += a[i] * b[j];
}

void add_into(const Poly& a, const Poly& b, Poly* out) {
  const size_t n = std::max(a.size(), b.size());
  out->assign(n, 0.0);
  Poly& r = *out;
  for (size_t i = 0; i < a.size(); ++i) r[n - a.size() + i] += a[i];
  for (size_t i = 0; i < b.size(); ++i) r[n - b.size() + i] += b[i];
}

void scale_into(const Poly& a, double k, Poly* out) {
  out->assign(a.begin(), a.end());
  for (double& c : *out) c *= k;
}

Poly multiply(const Poly& a, const Poly& b) {
  Poly r;
  multiply_into(a, b, &r);
  return r;
}

Poly add(const Poly& a, const Poly& b) {
  Poly r;
  add_into(a, b, &r);
  return r;
}

Poly scale(const Poly& a, double k) {
  Poly r;
  scale_into(a, k, &r);
  return r;
}

Poly derivative(const Poly& p) {
  const Poly q = trim(p);
  const int n = static_cast<int>(q.size()) - 1;
  if (n <= 0) return {0.0};
  Poly r(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) r[static_cast<size_t>(i)] = q[static_cast<size_t>(i)] * (n - i);
  return r;
}

namespace {
// trim() in place: drop the leading zeros, keep at least one coefficient.
void trim_in_place(Poly* p) {
  size_t i = 0;
  while (i + 1 < p->size() && (*p)[i] == 0.0) ++i;
  if (i > 0) p->erase(p->begin(), p->begin() + static_cast<std::ptrdiff_t>(i));
  if (p->empty()) p->push_back(0.0);
}
}  // namespace

ImagAxisParts imag_axis_parts(const Poly& p) {
  ImagAxisParts r;
  imag_axis_parts_into(p, &r);
  return r;
}

void imag_axis_parts_into(const Poly& p, ImagAxisParts* out) {
  size_t first = 0;  // trim(p), without the copy
  while (first + 1 < p.size() && p[first] == 0.0) ++first;
  const double zero = 0.0;
  const double* q = p.empty() ? &zero : p.data() + first;
  const int n = p.empty() ? 0 : static_cast<int>(p.size() - first) - 1;
  // Ascending coefficient c_k of s^k is q[n - k].
  const int ne = n / 2, no = (n - 1) / 2;
  out->even.assign(static_cast<size_t>(ne + 1), 0.0);
  out->odd.assign(static_cast<size_t>(std::max(no, 0) + 1), 0.0);
  for (int k = 0; k <= n; ++k) {
    const double c = q[n - k];
    if (k % 2 == 0) {
      const int m = k / 2;  // j^k = (-1)^m
      out->even[static_cast<size_t>(ne - m)] += (m % 2 == 0 ? c : -c);
    } else {
      const int m = (k - 1) / 2;  // j^k = j (-1)^m, w^k = w x^m
      out->odd[static_cast<size_t>(no - m)] += (m % 2 == 0 ? c : -c);
    }
  }
  trim_in_place(&out->even);
  trim_in_place(&out->odd);
}

std::vector<double> real_roots(const Poly& p, double lo, double hi) {
  size_t first = 0;  // trim, without the copy
  while (first + 1 < p.size() && p[first] == 0.0) ++first;
  const int d = p.empty() ? -1 : degree(p);
  if (d <= 0) return {};
  const double* q = p.data() + first;
  // Cauchy bound: every root satisfies |z| < 1 + max |a_i / a_n|.
  double bound = 0.0;
  for (int i = 1; i <= d; ++i) bound = std::max(bound, std::abs(q[i] / q[0]));
  bound = 1.0 + bound;
  if (!std::isfinite(bound)) bound = std::numeric_limits<double>::max();
  return roots_in(q, d, std::max(lo, -bound), std::min(hi, bound));
}

std::vector<double> real_roots(const Poly& p) {
  const double inf = std::numeric_limits<double>::infinity();
  return real_roots(p, -inf, inf);
}

std::vector<std::complex<double>> roots(const Poly& p) {
  const Poly q = trim(p);
  const int d = degree(q);
  std::vector<std::complex<double>> out;
  if (d <= 0) return out;
  // Roots at the origin exactly (trailing zeros) are split off: the companion solver would
  // return them only to rounding.
  int zeros = 0;
  while (zeros < d && q[static_cast<size_t>(d - zeros)] == 0.0) ++zeros;
  for (int i = 0; i < zeros; ++i) out.emplace_back(0.0, 0.0);
  const int m = d - zeros;
  if (m == 0) return out;
  if (m == 1) {
    out.emplace_back(-q[1] / q[0], 0.0);
    return out;
  }
  Eigen::VectorXd asc(m + 1);
  for (int k = 0; k <= m; ++k) asc(k) = q[static_cast<size_t>(m - k)];
  Eigen::PolynomialSolver<double, Eigen::Dynamic> solver;
  solver.compute(asc);
  for (int i = 0; i < solver.roots().size(); ++i) out.push_back(solver.roots()(i));
  return out;
}

bool is_hurwitz(const Poly& p) {
  size_t first = 0;  // trim: skip the leading zeros
  while (first + 1 < p.size() && p[first] == 0.0) ++first;
  const int n = p.empty() ? -1 : degree(p);
  if (n < 0) return false;
  if (n == 0) return true;
  // One scratch block (on the stack for n <= 30): q, then the Routh rows r0, r1, r2 of at most
  // cap entries each. The arithmetic is that of the row-by-row form, without its allocations.
  const size_t cap = static_cast<size_t>(n) / 2 + 2, need = static_cast<size_t>(n) + 1 + 3 * cap;
  double stack[96];
  std::vector<double> heap;
  double* q = need <= 96 ? stack : (heap.resize(need), heap.data());
  const double sign = p[first] < 0.0 ? -1.0 : 1.0;
  for (int i = 0; i <= n; ++i) q[i] = p[first + static_cast<size_t>(i)] * sign;
  for (int i = 0; i <= n; ++i)
    if (!(q[i] > 0.0)) return false;  // necessary: all coefficients positive
  // Balance first: s = a s' with a = (q_n / q_0)^(1/n) puts the roots around |s'| = 1 and the
  // coefficients in a comparable range (a positive scaling keeps the half-plane). Without it a
  // loop with a small dead time (Pade 6 of 0.01 s against a 1 s plant: coefficients over 20
  // decades) failed the relative pivot test below and was called unstable.
  const double a = std::pow(q[n] / q[0], 1.0 / n);
  if (std::isfinite(a) && a > 0.0) {
    double ak = 1.0;
    for (int i = 0; i <= n; ++i) {  // q_i (a s')^(n-i) / a^n = q_i a^(-i) s'^(n-i)
      q[i] *= ak;
      ak /= a;
    }
    const double lead = q[0];
    for (int i = 0; i <= n; ++i) q[i] /= lead;
  }
  // Routh array, two rows at a time, each entry with a first-order bound of its rounding error
  // (e0, e1, e2 beside r0, r1, r2): a pivot is zero when it is within a few times its own error
  // bound. A test relative to the rows' size instead called J = 1e17 (coefficients 4e14, 2.5e17,
  // 0.0125, 0.1: a2 a1 = 78 a3 a0) unstable, its third pivot 1e-14 of the second's.
  constexpr double kEps = 2.220446049250313e-16;
  double* r0 = q + n + 1;
  double* r1 = r0 + cap;
  double* r2 = r1 + cap;
  double errs[3 * 48];
  std::vector<double> err_heap;
  double* e0 = 3 * cap <= 3 * 48 ? errs : (err_heap.resize(3 * cap), err_heap.data());
  double* e1 = e0 + cap;
  double* e2 = e1 + cap;
  size_t n0 = 0, n1 = 0;
  for (int i = 0; i <= n; i += 2) e0[n0] = kEps * q[i], r0[n0++] = q[i];
  for (int i = 1; i <= n; i += 2) e1[n1] = kEps * q[i], r1[n1++] = q[i];
  for (int row = 1; row <= n; ++row) {
    if (n1 == 0) return false;
    if (!(r1[0] > 16.0 * e1[0])) return false;  // zero or negative pivot: not strictly Hurwitz
    size_t n2 = 0;
    for (size_t i = 0; i + 1 < std::max(n0, n1 + 1); ++i) {
      const double ai = (i + 1 < n0) ? r0[i + 1] : 0.0, eai = (i + 1 < n0) ? e0[i + 1] : 0.0;
      const double bi = (i + 1 < n1) ? r1[i + 1] : 0.0, ebi = (i + 1 < n1) ? e1[i + 1] : 0.0;
      const double t = r0[0] * bi / r1[0];
      r2[n2] = ai - t;
      // |d(ai - r0 bi / r1)| <= e(ai) + |t| (e(r0)/|r0| + e(r1)/|r1| + 3 eps) + |r0/r1| e(bi) + rounding
      e2[n2] = eai + std::abs(t) * (e0[0] / std::abs(r0[0]) + e1[0] / r1[0] + 3.0 * kEps) +
               std::abs(r0[0] / r1[0]) * ebi + kEps * std::abs(r2[n2]);
      ++n2;
    }
    while (n2 > 0 && r2[n2 - 1] == 0.0) --n2;
    double* old = r0;  // rotate: r0 <- r1, r1 <- r2, r2 <- the old r0's storage (errors alike)
    r0 = r1;
    n0 = n1;
    r1 = r2;
    n1 = n2;
    r2 = old;
    double* old_e = e0;
    e0 = e1;
    e1 = e2;
    e2 = old_e;
    if (row == n) break;
  }
  return true;
}

}  // namespace jointdyn
