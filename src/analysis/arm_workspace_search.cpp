// jointdyn/analysis/arm_workspace_search.cpp: the workspace searches. Halton points (radical
// inverses in the first primes), the best distinct starts kept while sampling, projected gradient
// refinement by central differences with Armijo backtracking and Barzilai-Borwein steps; and the
// grid with compass refinement.
#include "analysis/arm_workspace_search.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace jointdyn::analysis::workspace {

double Box::fold(int d, double q) const {
  const double l = lo[static_cast<size_t>(d)], s = span[static_cast<size_t>(d)];
  if (wraps[static_cast<size_t>(d)]) {
    double u = std::fmod(q - l, s);
    if (u < 0.0) u += s;
    return l + u;
  }
  return std::clamp(q, l, l + s);
}

Objectives::Objectives(const model::RigidBodyDynamics& dyn, const std::vector<JointDrive>& drives)
    : dyn_(dyn), n_(dyn.dof()) {
  rotor_ = Eigen::VectorXd::Zero(n_);
  for (int k = 0; k < n_; ++k) rotor_[k] = drives[static_cast<size_t>(k)].rotor_inertia_kg_m2;
  values_.resize(4 * n_);
  best.assign(static_cast<size_t>(4 * n_), std::numeric_limits<double>::infinity());
  best_q.assign(static_cast<size_t>(4 * n_), Eigen::VectorXd());
}

const Eigen::VectorXd& Objectives::eval(const Eigen::VectorXd& q, bool record) {
  ++evaluations;
  if (zero_.size() != q.size()) zero_ = Eigen::VectorXd::Zero(q.size());
  dyn_.mass_matrix_and_bias(q, zero_, M_, g_);  // at q' = 0 the bias is g
  for (int i = 0; i < n_; ++i) {
    const double mii = M_(i, i);
    double coupling = 0.0;
    for (int j = 0; j < n_; ++j)
      if (j != i) coupling = std::max(coupling, std::abs(M_(i, j)) / (mii + rotor_[i]));
    values_[4 * i + 0] = mii;
    values_[4 * i + 1] = -mii;
    values_[4 * i + 2] = -std::abs(g_[i]);
    values_[4 * i + 3] = -coupling;
  }
  for (int k = 0; record && k < 4 * n_; ++k)
    if (values_[k] < best[static_cast<size_t>(k)]) best[static_cast<size_t>(k)] = values_[k], best_q[static_cast<size_t>(k)] = q;
  return values_;
}

std::vector<int> objective_dims(const Box& box, int k) {
  if (k % 4 >= 2) return box.dims;
  std::vector<int> out;
  for (int d : box.dims)
    if (d > k / 4) out.push_back(d);
  return out;
}

namespace {

// The first `count` primes (Halton bases).
std::vector<int> primes(size_t count) {
  std::vector<int> p;
  for (int c = 2; p.size() < count; ++c) {
    bool prime = true;
    for (int d : p) {
      if (d * d > c) break;
      if (c % d == 0) {
        prime = false;
        break;
      }
    }
    if (prime) p.push_back(c);
  }
  return p;
}

// Radical inverse of i in base b: the digits of i mirrored about the point, in [0, 1).
double radical_inverse(unsigned long i, int b) {
  const double inv = 1.0 / b;
  double f = inv, r = 0.0;
  while (i > 0) {
    r += f * static_cast<double>(i % static_cast<unsigned long>(b));
    i /= static_cast<unsigned long>(b);
    f *= inv;
  }
  return r;
}

// The best `k` sample points of one objective that lie apart: no two within a quarter of a span
// of each other in every joint the objective depends on.
class DistinctBest {
 public:
  DistinctBest(int k, std::vector<int> dims, const Box& box) : k_(k), dims_(std::move(dims)), box_(box) {}
  void offer(double v, const Eigen::VectorXd& q) {
    if (static_cast<int>(v_.size()) == k_ && v >= v_.back()) return;
    for (size_t e = 0; e < q_.size(); ++e)
      if (near(q, q_[e])) {
        if (v < v_[e]) v_[e] = v, q_[e] = q, sort();
        return;
      }
    v_.push_back(v), q_.push_back(q);
    sort();
    if (static_cast<int>(v_.size()) > k_) v_.pop_back(), q_.pop_back();
  }
  const std::vector<Eigen::VectorXd>& points() const { return q_; }
  double best() const { return v_.empty() ? std::numeric_limits<double>::infinity() : v_.front(); }

 private:
  bool near(const Eigen::VectorXd& a, const Eigen::VectorXd& b) const {
    for (int d : dims_) {
      const double s = box_.span[static_cast<size_t>(d)];
      double delta = std::abs(a[d] - b[d]);
      if (box_.wraps[static_cast<size_t>(d)]) delta = std::min(delta, s - delta);
      if (delta >= 0.25 * s) return false;
    }
    return true;
  }
  void sort() {  // insertion sort by value (k is small), q alongside
    for (size_t i = 1; i < v_.size(); ++i)
      for (size_t j = i; j > 0 && v_[j] < v_[j - 1]; --j) std::swap(v_[j], v_[j - 1]), std::swap(q_[j], q_[j - 1]);
  }
  int k_;
  std::vector<int> dims_;
  const Box& box_;
  std::vector<double> v_;
  std::vector<Eigen::VectorXd> q_;
};

constexpr double kTwoPi = 2.0 * 3.14159265358979323846;
// Two refinements agree when their values are within this of each other, relative: a design reads
// an extreme to a few digits, so two basins giving the same value to 1e-6 confirm it.
constexpr double kAgree = 1e-6;

// A trigonometric polynomial of degree <= 2 in phi, fitted exactly from its values at
// phi_j = 2 pi j / 5 (the discrete Fourier transform of 5 samples).
struct Trig2 {
  double a0 = 0, a1 = 0, b1 = 0, a2 = 0, b2 = 0;
  static Trig2 fit(const double v[5]) {
    Trig2 t;
    for (int j = 0; j < 5; ++j) {
      const double p = kTwoPi * j / 5.0;
      t.a0 += v[j] / 5.0;
      t.a1 += 0.4 * v[j] * std::cos(p), t.b1 += 0.4 * v[j] * std::sin(p);
      t.a2 += 0.4 * v[j] * std::cos(2 * p), t.b2 += 0.4 * v[j] * std::sin(2 * p);
    }
    return t;
  }
  double operator()(double phi) const {
    return a0 + a1 * std::cos(phi) + b1 * std::sin(phi) + a2 * std::cos(2 * phi) + b2 * std::sin(2 * phi);
  }
};

// Objective k along one joint: the fitted curves of the M and g entries it needs.
struct Curve {
  int type = 0;  // k % 4: M_ii, -M_ii, -|g_i|, -coupling
  int i = 0;
  double rotor = 0.0;
  Trig2 mii, gi;
  std::vector<Trig2> mij;  // j != i
  double operator()(double phi) const {
    switch (type) {
      case 0: return mii(phi);
      case 1: return -mii(phi);
      case 2: return -std::abs(gi(phi));
      default: {
        double c = 0.0;
        const double den = mii(phi) + rotor;
        for (const Trig2& t : mij) c = std::max(c, std::abs(t(phi)) / den);
        return -c;
      }
    }
  }
};

// The minimum of a curve over [lo, hi] (phi, relative to the current angle): a 240-point scan,
// then golden section in the best cell. The curve is exact, so this costs no evaluation.
double argmin_on(const Curve& c, double lo, double hi) {
  constexpr int kScan = 240;
  double best_phi = lo, best = c(lo);
  for (int s = 1; s <= kScan; ++s) {
    const double phi = lo + (hi - lo) * s / kScan;
    const double v = c(phi);
    if (v < best) best = v, best_phi = phi;
  }
  const double cell = (hi - lo) / kScan;
  double a = std::max(lo, best_phi - cell), b = std::min(hi, best_phi + cell);
  constexpr double kGolden = 0.6180339887498949;
  double x1 = b - kGolden * (b - a), x2 = a + kGolden * (b - a), f1 = c(x1), f2 = c(x2);
  for (int it = 0; it < 60 && b - a > 1e-13; ++it) {
    if (f1 < f2) b = x2, x2 = x1, f2 = f1, x1 = b - kGolden * (b - a), f1 = c(x1);
    else a = x1, x1 = x2, f1 = f2, x2 = a + kGolden * (b - a), f2 = c(x2);
  }
  const double phi = 0.5 * (a + b);
  return c(phi) < best ? phi : best_phi;
}

// Exact coordinate descent of objective k from q within `budget` evaluations; returns f at the
// end. Along one joint every entry of M(q) is a trigonometric polynomial of degree <= 2 in that
// angle (M is quadratic in each joint's rotation) and g of degree 1, so 5 evaluations give each
// curve exactly; the curve's best point within the range (or the period) is taken, and the model
// is evaluated there to confirm it.
double refine_coordinates(Objectives& obj, int k, const std::vector<int>& dims, const Box& box, long budget,
                          Eigen::VectorXd& q) {
  if (budget < 1) return std::numeric_limits<double>::infinity();
  const long stop_at = obj.evaluations + budget;
  const int n = static_cast<int>(q.size()), i = k / 4;
  double f = obj.eval(q)[k];
  Curve c;
  c.type = k % 4, c.i = i, c.rotor = obj.rotor(i);
  c.mij.resize(static_cast<size_t>(n > 0 ? n - 1 : 0));
  std::vector<Eigen::MatrixXd> Ms(5);
  std::vector<Eigen::VectorXd> gs(5);
  for (int sweep = 0; sweep < 200; ++sweep) {
    const double f_start = f;
    for (int d : dims) {
      if (obj.evaluations + 6 > stop_at) return f;
      for (int j = 0; j < 5; ++j) {
        Eigen::VectorXd t = q;
        // Outside the range is fine for the fit, but such a pose is no extreme: not recorded.
        const size_t dd = static_cast<size_t>(d);
        t[d] = box.wraps[dd] ? box.fold(d, q[d] + kTwoPi * j / 5.0) : q[d] + kTwoPi * j / 5.0;
        obj.eval(t, box.wraps[dd] || t[d] <= box.lo[dd] + box.span[dd]);
        Ms[static_cast<size_t>(j)] = obj.M();
        gs[static_cast<size_t>(j)] = obj.g();
      }
      double v[5];
      for (int j = 0; j < 5; ++j) v[j] = Ms[static_cast<size_t>(j)](i, i);
      c.mii = Trig2::fit(v);
      for (int j = 0; j < 5; ++j) v[j] = gs[static_cast<size_t>(j)][i];
      c.gi = Trig2::fit(v);
      if (c.type == 3)
        for (int col = 0, m = 0; col < n; ++col) {
          if (col == i) continue;
          for (int j = 0; j < 5; ++j) v[j] = Ms[static_cast<size_t>(j)](i, col);
          c.mij[static_cast<size_t>(m++)] = Trig2::fit(v);
        }
      const size_t dd = static_cast<size_t>(d);
      const double lo = box.wraps[dd] ? 0.0 : box.lo[dd] - q[d];
      const double hi = box.wraps[dd] ? kTwoPi : box.lo[dd] + box.span[dd] - q[d];
      const double phi = argmin_on(c, lo, hi);
      if (!(c(phi) < f - 1e-15 * (1.0 + std::abs(f)))) continue;
      Eigen::VectorXd t = q;
      t[d] = box.fold(d, q[d] + phi);
      const double ft = obj.eval(t)[k];
      if (ft < f) q = t, f = ft;
    }
    if (f_start - f <= 1e-13 * (1.0 + std::abs(f))) break;
  }
  return f;
}

// Projected gradient descent of objective k from q within `budget` evaluations (central
// differences, Armijo backtracking, Barzilai-Borwein steps): the polish after the coordinate
// descent, which can crawl along a curved valley. Returns f at the end, q is left there.
double refine_gradient(Objectives& obj, int k, const std::vector<int>& dims, const Box& box, long budget,
                       Eigen::VectorXd& q) {
  if (budget < 1) return std::numeric_limits<double>::infinity();
  const long stop_at = obj.evaluations + budget;
  double f = obj.eval(q)[k];
  const size_t m = dims.size();
  Eigen::VectorXd grad(static_cast<Eigen::Index>(m)), prev_grad, step;
  double alpha = -1.0;
  while (obj.evaluations + static_cast<long>(2 * m + 1) <= stop_at) {
    for (size_t a = 0; a < m; ++a) {  // central differences, one-sided at a bound
      const int d = dims[a];
      const double h = 1e-6 * box.span[static_cast<size_t>(d)];
      Eigen::VectorXd qp = q, qm = q;
      qp[d] = box.fold(d, q[d] + h);
      qm[d] = box.fold(d, q[d] - h);
      const double hp = box.wraps[static_cast<size_t>(d)] ? h : qp[d] - q[d];
      const double hm = box.wraps[static_cast<size_t>(d)] ? h : q[d] - qm[d];
      const double fp = hp > 0.0 ? obj.eval(qp)[k] : f, fm = hm > 0.0 ? obj.eval(qm)[k] : f;
      double g = (hp + hm) > 0.0 ? (fp - fm) / (hp + hm) : 0.0;
      // Projected: at a bound, a gradient pushing out of the box is no descent direction.
      const double l = box.lo[static_cast<size_t>(d)], u = l + box.span[static_cast<size_t>(d)];
      if (!box.wraps[static_cast<size_t>(d)] && ((q[d] <= l && g > 0.0) || (q[d] >= u && g < 0.0))) g = 0.0;
      grad[static_cast<Eigen::Index>(a)] = g;
    }
    const double gmax = grad.cwiseAbs().maxCoeff();
    if (gmax <= 1e-12 * (1.0 + std::abs(f))) break;
    if (alpha <= 0.0 || step.size() == 0) {
      alpha = 0.05 / gmax;  // first step: 0.05 rad in the steepest joint
    } else {
      const Eigen::VectorXd y = grad - prev_grad;
      const double sy = step.dot(y);
      alpha = sy > 0.0 ? step.squaredNorm() / sy : 0.05 / gmax;
      alpha = std::min(alpha, 1.0 / gmax);  // never more than a radian a step
    }
    bool accepted = false;
    Eigen::VectorXd qn = q;
    for (int back = 0; back < 40 && obj.evaluations < stop_at; ++back, alpha *= 0.5) {
      double decrease = 0.0;
      for (size_t a = 0; a < m; ++a) {
        const size_t d = static_cast<size_t>(dims[a]);
        qn[dims[a]] = box.fold(dims[a], q[dims[a]] - alpha * grad[static_cast<Eigen::Index>(a)]);
        double dq = q[dims[a]] - qn[dims[a]];
        if (box.wraps[d]) dq = std::remainder(dq, box.span[d]);
        decrease += grad[static_cast<Eigen::Index>(a)] * dq;
      }
      const double fn = obj.eval(qn)[k];
      if (fn <= f - 1e-4 * decrease && fn < f) {
        step.resize(static_cast<Eigen::Index>(m));
        for (size_t a = 0; a < m; ++a) {
          const size_t d = static_cast<size_t>(dims[a]);
          double dq = qn[dims[a]] - q[dims[a]];
          if (box.wraps[d]) dq = std::remainder(dq, box.span[d]);
          step[static_cast<Eigen::Index>(a)] = dq;
        }
        accepted = true;
        q = qn, f = fn;
        break;
      }
    }
    if (!accepted || step.cwiseAbs().maxCoeff() < 1e-12) break;
    prev_grad = grad;
  }
  return f;
}

// Bounded compass search of objective k from q over dims (the grid's refinement).
void refine_compass(Objectives& obj, int k, const std::vector<int>& dims, const Box& box, int grid, Eigen::VectorXd q) {
  double f = obj.eval(q)[k];
  std::vector<double> step, tol;
  for (int d : dims) {
    const double span = box.span[static_cast<size_t>(d)];
    step.push_back(box.wraps[static_cast<size_t>(d)] ? span / grid : span / (grid - 1));
    tol.push_back(1e-10 * span);
  }
  for (int iter = 0; iter < 10000; ++iter) {
    bool improved = false;
    for (size_t a = 0; a < dims.size(); ++a)
      for (double sign : {1.0, -1.0}) {
        Eigen::VectorXd t = q;
        t[dims[a]] = box.fold(dims[a], t[dims[a]] + sign * step[a]);
        const double ft = obj.eval(t)[k];
        if (ft < f) {
          q = t, f = ft, improved = true;
          break;
        }
      }
    if (improved) continue;
    bool done = true;
    for (size_t a = 0; a < dims.size(); ++a) {
      step[a] *= 0.5;
      done = done && step[a] < tol[a];
    }
    if (done) return;
  }
}

// The refinements of one objective: where each ended and its value there.
struct Ends {
  std::vector<double> f;
  std::vector<Eigen::VectorXd> q;
  //! How many ended within kAgree relative of best (an absolute 1e-12 for a value near 0).
  int agreeing(double best) const {
    int n = 0;
    for (double e : f) n += std::abs(e - best) <= kAgree * std::abs(best) + 1e-12;
    return n;
  }
};

// Phase 3, confirmation, within `budget` evaluations: an extreme whose refinements do not yet
// agree (two or more within kAgree of the best) is refined further, in rounds: each of its
// refinements continued from where it ended (a budget-limited descent that had not converged
// finishes), then, when that leaves it unconfirmed, one more refinement from its next spare
// distinct start (a multi-modal extreme: another basin may reach the best). A refinement's value
// only improves, and it stays a descent from its own start, so agreement still means two starts.
void confirm(Objectives& obj, const Box& box, const std::vector<DistinctBest>& keep, int starts, long budget,
             std::vector<Ends>* ends) {
  const int K = obj.count();
  const long stop_at = obj.evaluations + budget;
  std::vector<size_t> spare(static_cast<size_t>(K), static_cast<size_t>(starts));
  for (int round = 0; round < 4 * starts; ++round) {
    std::vector<int> open;
    size_t work = 0;
    for (int k = 0; k < K; ++k) {
      Ends& e = (*ends)[static_cast<size_t>(k)];
      if (objective_dims(box, k).empty() || e.agreeing(obj.best[static_cast<size_t>(k)]) >= 2) continue;
      if (round > 0 && spare[static_cast<size_t>(k)] < keep[static_cast<size_t>(k)].points().size()) {
        e.q.push_back(keep[static_cast<size_t>(k)].points()[spare[static_cast<size_t>(k)]++]);
        e.f.push_back(std::numeric_limits<double>::infinity());
      }
      open.push_back(k);
      work += e.q.size();
    }
    if (open.empty() || work == 0) return;
    const long per = (stop_at - obj.evaluations) / static_cast<long>(work) / (round == 0 ? 2 : 1);
    if (per < 100) return;
    for (int k : open) {
      const std::vector<int> dims = objective_dims(box, k);
      Ends& e = (*ends)[static_cast<size_t>(k)];
      for (size_t s = 0; s < e.q.size() && obj.evaluations + per <= stop_at; ++s) {
        if (e.agreeing(obj.best[static_cast<size_t>(k)]) >= 2) break;
        refine_coordinates(obj, k, dims, box, per / 2, e.q[s]);
        e.f[s] = std::min(e.f[s], refine_gradient(obj, k, dims, box, per - per / 2, e.q[s]));
      }
    }
  }
}

}  // namespace

std::vector<ExtremeCheck> halton_search(Objectives& obj, const Box& box, long samples, long refine_budget,
                                        const WorkspaceOptions& options) {
  const int K = obj.count();
  std::vector<DistinctBest> keep;
  // Twice the starts are kept: the second half are spares for confirmation (phase 3).
  for (int k = 0; k < K; ++k) keep.emplace_back(4 * options.starts, objective_dims(box, k), box);
  const std::vector<int> bases = primes(box.dims.size());
  Eigen::VectorXd q = box.rest;
  // Index from 1: point 0 is the box's corner in every joint at once.
  for (long i = 1; i <= samples; ++i) {
    for (size_t a = 0; a < box.dims.size(); ++a) {
      const int d = box.dims[a];
      q[d] = box.lo[static_cast<size_t>(d)] +
             box.span[static_cast<size_t>(d)] * radical_inverse(static_cast<unsigned long>(i), bases[a]);
    }
    const Eigen::VectorXd& v = obj.eval(q);
    for (int k = 0; k < K; ++k) keep[static_cast<size_t>(k)].offer(v[k], q);
  }
  std::vector<ExtremeCheck> checks(static_cast<size_t>(K));
  if (!options.refine) return checks;
  const long refine_start = obj.evaluations;
  std::vector<double> sample_best(static_cast<size_t>(K));
  for (int k = 0; k < K; ++k) sample_best[static_cast<size_t>(k)] = keep[static_cast<size_t>(k)].best();
  // Phase 1 (three fifths of the budget): every objective from each of its `starts` best distinct
  // points, the budget shared out as it goes (what a converged search leaves, the later ones get).
  // Phase 2 (a tenth): each objective polished from its best pose so far (which may come from
  // another search). Phase 3 (the rest): confirmation, below.
  long left = refine_budget - refine_budget / 5 - refine_budget / 5;
  int searches = 0;
  for (int k = 0; k < K; ++k)
    if (!objective_dims(box, k).empty())
      searches += std::min(options.starts, static_cast<int>(keep[static_cast<size_t>(k)].points().size()));
  std::vector<Ends> ends(static_cast<size_t>(K));
  for (int k = 0; k < K; ++k) {
    const std::vector<int> dims = objective_dims(box, k);
    if (dims.empty()) continue;  // constant: nothing to refine
    const auto& points = keep[static_cast<size_t>(k)].points();
    for (size_t s = 0; s < points.size() && static_cast<int>(s) < options.starts; ++s) {
      const long per = left / std::max(1, searches--);
      const long used0 = obj.evaluations;
      Eigen::VectorXd q = points[s];
      refine_coordinates(obj, k, dims, box, per / 2, q);
      ends[static_cast<size_t>(k)].f.push_back(refine_gradient(obj, k, dims, box, per - per / 2, q));
      ends[static_cast<size_t>(k)].q.push_back(q);
      left -= obj.evaluations - used0;
    }
  }
  left += refine_budget / 10;
  int polishes = 0;
  for (int k = 0; k < K; ++k) polishes += !objective_dims(box, k).empty();
  for (int k = 0; k < K; ++k) {
    const std::vector<int> dims = objective_dims(box, k);
    if (dims.empty()) continue;
    const long per = left / std::max(1, polishes--);
    const long used0 = obj.evaluations;
    Eigen::VectorXd q = obj.best_q[static_cast<size_t>(k)];
    refine_coordinates(obj, k, dims, box, per / 2, q);
    refine_gradient(obj, k, dims, box, per - per / 2, q);
    left -= obj.evaluations - used0;
  }
  confirm(obj, box, keep, options.starts, refine_budget - (obj.evaluations - refine_start), &ends);
  for (Ends& e : ends)  // a spare start the budget did not reach is no refinement
    for (size_t s = e.f.size(); s-- > 0;)
      if (std::isinf(e.f[s])) e.f.erase(e.f.begin() + static_cast<long>(s)), e.q.erase(e.q.begin() + static_cast<long>(s));
  for (int k = 0; k < K; ++k) {
    ExtremeCheck& c = checks[static_cast<size_t>(k)];
    const double best = obj.best[static_cast<size_t>(k)];
    c.refinements = static_cast<int>(ends[static_cast<size_t>(k)].f.size());
    c.agreeing = ends[static_cast<size_t>(k)].agreeing(best);
    c.gain = std::abs(best) > 0.0 ? (sample_best[static_cast<size_t>(k)] - best) / std::abs(best) : 0.0;
  }
  return checks;
}

void grid_search(Objectives& obj, const Box& box, const WorkspaceOptions& options) {
  const std::vector<int>& dims = box.dims;
  const int G = options.grid;
  std::vector<int> idx(dims.size(), 0);
  for (;;) {  // an odometer over dims
    Eigen::VectorXd q = box.rest;
    for (size_t a = 0; a < dims.size(); ++a) {
      const size_t d = static_cast<size_t>(dims[a]);
      if (box.wraps[d]) q[dims[a]] = box.lo[d] + box.span[d] * idx[a] / G;  // one period, its end is its start
      else q[dims[a]] = idx[a] == G - 1 ? box.lo[d] + box.span[d] : box.lo[d] + box.span[d] * idx[a] / (G - 1);
    }
    obj.eval(q);
    size_t a = 0;
    while (a < idx.size() && ++idx[a] == G) idx[a++] = 0;
    if (a == idx.size()) break;
  }
  if (!options.refine || dims.empty()) return;
  for (int k = 0; k < obj.count(); ++k)
    refine_compass(obj, k, dims, box, G, obj.best_q[static_cast<size_t>(k)]);
}

}  // namespace jointdyn::analysis::workspace
