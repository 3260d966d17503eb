// jointdyn/design/optimize.cpp: global stage + local refine over the log box, best strictly
// feasible evaluated point kept, discrete variables enumerated, proof grid and objective map.
#include "design/optimize.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>

#include "core/format.hpp"
#include "design/nlopt_backend.hpp"

namespace jointdyn::design {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string fmt(double v, int sig = 6) { return std::isnan(v) ? "-" : core::format_g(v, sig); }

bool is_frequency(const std::string& name) { return name.find("rad_s") != std::string::npos; }

bool active(const ConstraintValue& c, double tol) {
  if (!std::isfinite(c.value)) return false;
  const double scale = is_frequency(c.name) ? std::abs(c.bound) : 1.0;
  return std::abs(c.value - c.bound) <= tol * std::max(scale, 1e-300);
}

// Evaluates the model at full x (values), with a small cache so that NLopt's objective and
// constraint callbacks at the same x (and finite-difference points) cost one evaluation.
class Tracker {
 public:
  explicit Tracker(const DesignProblem& p) : p_(p), best_g_(p.constraints.size(), kMissing * 10) {
    best_value_.assign(p.constraints.size(), kNaN);
  }
  const Evaluation& at(const std::vector<double>& x) {
    for (const auto& e : cache_)
      if (e.x == x) return e;
    Evaluation e = evaluate(p_, x);
    ++evals_;
    for (size_t i = 0; i < e.constraints.size(); ++i)
      if (e.constraints[i].g < best_g_[i]) {
        best_g_[i] = e.constraints[i].g;
        best_value_[i] = e.constraints[i].value;
      }
    consider(e, &combo_);
    consider(e, &overall_);
    cache_.push_front(std::move(e));
    if (cache_.size() > 16) cache_.pop_back();
    return cache_.front();
  }
  struct Best {
    bool have_feasible = false;
    Evaluation feasible;
    bool have_any = false;
    Evaluation least_violation;
  };
  void new_combo() { combo_ = Best{}; }
  const Best& combo() const { return combo_; }
  const Best& overall() const { return overall_; }
  int evaluations() const { return evals_; }
  const std::vector<double>& best_value() const { return best_value_; }
  const std::vector<double>& best_g() const { return best_g_; }

 private:
  static void consider(const Evaluation& e, Best* b) {
    if (e.feasible && (!b->have_feasible || e.objective_internal > b->feasible.objective_internal)) {
      b->feasible = e;
      b->have_feasible = true;
    }
    if (!b->have_any || e.max_violation < b->least_violation.max_violation ||
        (e.max_violation == b->least_violation.max_violation &&
         e.objective_internal > b->least_violation.objective_internal)) {
      b->least_violation = e;
      b->have_any = true;
    }
  }
  const DesignProblem& p_;
  std::deque<Evaluation> cache_;
  int evals_ = 0;
  Best combo_, overall_;
  std::vector<double> best_g_, best_value_;
};

// Every combination of the discrete variables' choices (one empty combination when none).
std::vector<std::vector<double>> combinations(const DesignProblem& p) {
  std::vector<std::vector<double>> out{{}};
  for (const auto& v : p.variables) {
    if (!v.discrete()) continue;
    std::vector<std::vector<double>> next;
    for (const auto& c : out)
      for (double ch : v.choices) {
        auto d = c;
        d.push_back(ch);
        next.push_back(d);
      }
    out = next;
  }
  return out;
}

// Full x from the continuous coordinates z (log10) and one discrete combination.
std::vector<double> full_x(const DesignProblem& p, const std::vector<double>& z, const std::vector<double>& combo) {
  std::vector<double> x(p.variables.size());
  size_t iz = 0, ic = 0;
  for (size_t i = 0; i < p.variables.size(); ++i)
    x[i] = p.variables[i].discrete() ? combo[ic++] : std::pow(10.0, z[iz++]);
  return x;
}

const char* global_nlopt_name(GlobalAlgorithm a) {
  switch (a) {
    case GlobalAlgorithm::Isres: return "GN_ISRES";
    case GlobalAlgorithm::Direct: return "GN_ORIG_DIRECT_L";
    case GlobalAlgorithm::None: break;
  }
  return "";
}
const char* local_nlopt_name(LocalAlgorithm a) {
  switch (a) {
    case LocalAlgorithm::Cobyla: return "LN_COBYLA";
    case LocalAlgorithm::Slsqp: return "LD_SLSQP";
    case LocalAlgorithm::None: break;
  }
  return "";
}

void grid_axes(const DesignProblem& p, int n, std::vector<std::vector<double>>* axes, std::vector<double>* spacing) {
  for (const auto& v : p.variables) {
    if (v.discrete()) {
      axes->push_back(v.choices);
      spacing->push_back(0.0);
      continue;
    }
    std::vector<double> a;
    const double l0 = std::log10(v.lo), l1 = std::log10(v.hi);
    const int m = (v.lo == v.hi) ? 1 : n;
    for (int k = 0; k < m; ++k) a.push_back(std::pow(10.0, m == 1 ? l0 : l0 + (l1 - l0) * k / (m - 1)));
    a.front() = v.lo;
    if (m > 1) a.back() = v.hi;
    axes->push_back(a);
    spacing->push_back(m > 1 ? (l1 - l0) / (m - 1) : 0.0);
  }
}
}  // namespace

const char* to_string(GlobalAlgorithm a) {
  switch (a) {
    case GlobalAlgorithm::None: return "none";
    case GlobalAlgorithm::Isres: return "isres";
    case GlobalAlgorithm::Direct: return "direct";
  }
  return "?";
}
const char* to_string(LocalAlgorithm a) {
  switch (a) {
    case LocalAlgorithm::None: return "none";
    case LocalAlgorithm::Cobyla: return "cobyla";
    case LocalAlgorithm::Slsqp: return "slsqp";
  }
  return "?";
}
bool parse_global_algorithm(const std::string& s, GlobalAlgorithm* out) {
  if (s == "none") *out = GlobalAlgorithm::None;
  else if (s == "isres") *out = GlobalAlgorithm::Isres;
  else if (s == "direct") *out = GlobalAlgorithm::Direct;
  else return false;
  return true;
}
bool parse_local_algorithm(const std::string& s, LocalAlgorithm* out) {
  if (s == "none") *out = LocalAlgorithm::None;
  else if (s == "cobyla") *out = LocalAlgorithm::Cobyla;
  else if (s == "slsqp") *out = LocalAlgorithm::Slsqp;
  else return false;
  return true;
}

const char* to_string(DesignStatus s) {
  switch (s) {
    case DesignStatus::Converged: return "converged";
    case DesignStatus::MaxEvaluations: return "max_evaluations";
    case DesignStatus::RoundoffLimited: return "roundoff_limited";
    case DesignStatus::NotRun: return "not_run";
    case DesignStatus::Infeasible: return "infeasible";
    case DesignStatus::ObjectiveError: return "objective_error";
    case DesignStatus::Failed: return "failed";
  }
  return "?";
}

bool DesignOptions::IsValid(std::string* error) const {
  auto fail = [&](const char* m) {
    if (error) *error = m;
    return false;
  };
  if (global == GlobalAlgorithm::None && local == LocalAlgorithm::None) return fail("global and local stages are both 'none'");
  if (global_max_evals < 0 || local_max_evals < 0) return fail("evaluation budgets must be >= 0 (0 = automatic)");
  if (isres_population < 0) return fail("isres population must be >= 0 (0 = automatic)");
  if (!(xtol_log10 > 0.0) || !(ftol_rel >= 0.0) || !(constraint_tol >= 0.0) || !(active_tol > 0.0))
    return fail("tolerances must be xtol_log10 > 0, ftol_rel >= 0, constraint_tol >= 0, active_tol > 0");
  if (verify_grid < 0 || verify_grid == 1) return fail("verify_grid must be 0 (off) or >= 2 points per axis");
  return true;
}

GridResult verify_grid(const DesignProblem& p, int n, double /*active_tol*/) {
  GridResult g;
  g.points_per_axis = n;
  std::vector<std::vector<double>> axes;
  grid_axes(p, n, &axes, &g.spacing_log10);
  const size_t d = axes.size();
  std::vector<size_t> idx(d, 0);
  double best = -std::numeric_limits<double>::infinity();
  std::vector<double> x(d);
  while (true) {
    for (size_t i = 0; i < d; ++i) x[i] = axes[i][idx[i]];
    const Evaluation e = evaluate(p, x);
    ++g.evaluations;
    if (e.feasible && e.objective_internal > best) {
      best = e.objective_internal;
      g.found_feasible = true;
      g.x = x;
      g.objective = e.objective;
    }
    size_t k = 0;
    while (k < d && ++idx[k] == axes[k].size()) idx[k++] = 0;
    if (k == d) break;
  }
  return g;
}

MapGrid objective_map(const DesignProblem& p, const std::vector<double>& x0, size_t ix, size_t iy, int nx, int ny) {
  MapGrid m;
  auto axis = [](const Variable& v, int n) {
    std::vector<double> a;
    const double l0 = std::log10(v.discrete() ? *std::min_element(v.choices.begin(), v.choices.end()) : v.lo);
    const double l1 = std::log10(v.discrete() ? *std::max_element(v.choices.begin(), v.choices.end()) : v.hi);
    for (int k = 0; k < n; ++k) a.push_back(std::pow(10.0, n == 1 ? l0 : l0 + (l1 - l0) * k / (n - 1)));
    return a;
  };
  m.xs = axis(p.variables[ix], nx);
  m.ys = axis(p.variables[iy], ny);
  std::vector<double> x = x0;
  for (double yv : m.ys)
    for (double xv : m.xs) {
      x[ix] = xv;
      x[iy] = yv;
      const Evaluation e = evaluate(p, x);
      m.objective.push_back(e.objective);
      m.feasible.push_back(e.feasible ? 1 : 0);
    }
  return m;
}

namespace {

// A variable with lo == hi is fixed: enumerate its one value instead of searching a flat axis.
DesignProblem with_fixed_axes_enumerated(const DesignProblem& problem) {
  DesignProblem p = problem;
  for (auto& v : p.variables)
    if (!v.discrete() && v.lo == v.hi && v.lo > 0.0) v.choices = {v.lo};
  return p;
}

// The starting design, for comparison (not counted in the evaluations).
void record_start_design(const DesignProblem& p, DesignSummary* s) {
  for (const auto& v : p.variables) s->start_x.push_back(get_design_param(p.joint, v.name));
  try {
    const Evaluation e0 = evaluate(p, s->start_x);
    s->start_objective = e0.objective;
    s->start_feasible = e0.feasible;
  } catch (const std::exception&) {
  }
}

// The log10 box of the continuous variables and the stages' budgets.
struct SearchBox {
  std::vector<double> lo, hi;
  size_t d = 0;  // continuous variables
  int global_evals = 0, local_evals = 0, population = 0;
};

SearchBox search_box(const DesignProblem& p, const DesignOptions& o) {
  SearchBox b;
  for (const auto& v : p.variables)
    if (!v.discrete()) {
      b.lo.push_back(std::log10(v.lo));
      b.hi.push_back(std::log10(v.hi));
    }
  const size_t d = b.d = b.lo.size();
  b.global_evals = o.global_max_evals > 0 ? o.global_max_evals : static_cast<int>(40 * d * d);
  b.local_evals = o.local_max_evals > 0 ? o.local_max_evals : static_cast<int>(100 * d);
  b.population = o.isres_population > 0 ? o.isres_population : static_cast<int>(10 * (d + 1));
  return b;
}

// How the search went: the model's error or NLopt's failure (either stops it), and the result
// of the combination that holds the overall best point.
struct SearchState {
  std::string error, failure;
  int best_local_result = 0;
  bool best_from_failed = false;
};

// One NLopt stage from z0; its report appended to s, its error or failure into st.
detail::NloptOutcome run_stage(const detail::NloptSettings& sets, const SearchBox& box, const std::vector<double>& z0,
                               const detail::Fn& f, const std::vector<detail::Fn>& gs, const char* stage, Tracker& t,
                               SearchState* st, DesignSummary* s) {
  const int before = t.evaluations();
  const auto r = detail::run_nlopt(sets, box.lo, box.hi, z0, f, gs);
  s->stages.push_back({sets.algorithm, r.result, r.result_name, t.evaluations() - before});
  if (!r.error.empty()) st->error = r.error;
  if (!r.failure.empty()) st->failure = std::string(stage) + " stage: " + r.failure;
  return r;
}

// The local refine starts from the combination's best point so far (feasible, else the least
// violating; the box centre without either), with steps of ~1/(global samples per axis).
detail::NloptSettings local_settings(const DesignOptions& o, const SearchBox& box) {
  detail::NloptSettings lsets;
  lsets.algorithm = local_nlopt_name(o.local);
  lsets.max_evals = box.local_evals;
  lsets.xtol_abs = o.xtol_log10;
  lsets.ftol_rel = o.ftol_rel;
  lsets.constraint_tol = o.constraint_tol;
  double span = 0.0;
  for (size_t i = 0; i < box.d; ++i) span = std::max(span, box.hi[i] - box.lo[i]);
  lsets.initial_step = span > 0.0 ? span / std::max(4.0, std::pow(box.global_evals, 1.0 / box.d)) : 0.0;
  return lsets;
}

std::vector<double> local_start(const DesignProblem& p, const Tracker& t, std::vector<double> z0) {
  const auto& b = t.combo();
  const Evaluation* from = b.have_feasible ? &b.feasible : b.have_any ? &b.least_violation : nullptr;
  if (from) {
    size_t iz = 0;
    for (size_t i = 0; i < p.variables.size(); ++i)
      if (!p.variables[i].discrete()) z0[iz++] = std::log10(from->x[i]);
  }
  return z0;
}

// Robust design with an objective that differs between scenarios: the local refine in epigraph
// form, maximise t subject to t <= objective at every scenario and the worst-case constraints,
// so the max-min objective becomes a smooth problem with one more variable t (log10 box kept;
// t starts at the worst objective at z1, within +-100 of it).
bool wants_epigraph(const DesignProblem& p, const Evaluation& e) {
  if (p.scenarios.size() < 2 || e.scenario_objectives.empty()) return false;
  const auto [lo, hi] = std::minmax_element(e.scenario_objectives.begin(), e.scenario_objectives.end());
  return *hi - *lo > 1e-12 * std::max(1.0, std::abs(*hi));
}

detail::NloptOutcome run_epigraph(const DesignProblem& p, const DesignOptions& o, const SearchBox& box,
                                  const std::vector<double>& z1, const std::vector<double>& combo,
                                  const std::vector<detail::Fn>& gs, Tracker& t, SearchState* st, DesignSummary* s) {
  const double t0 = t.at(full_x(p, z1, combo)).objective_internal;
  SearchBox eb = box;
  eb.lo.push_back(t0 - 100.0);
  eb.hi.push_back(t0 + 100.0);
  eb.d += 1;
  auto zpart = [](const std::vector<double>& zt) { return std::vector<double>(zt.begin(), zt.end() - 1); };
  std::vector<detail::Fn> egs;
  for (const auto& g : gs) egs.push_back([g, zpart](const std::vector<double>& zt) { return g(zpart(zt)); });
  for (size_t k = 0; k < p.scenarios.size(); ++k)
    egs.push_back([&, k, zpart](const std::vector<double>& zt) {
      return zt.back() - t.at(full_x(p, zpart(zt), combo)).scenario_objectives[k];
    });
  const detail::Fn f = [](const std::vector<double>& zt) { return -zt.back(); };
  std::vector<double> zt0 = z1;
  zt0.push_back(t0);
  auto r = run_stage(local_settings(o, box), eb, zt0, f, egs, "local", t, st, s);
  s->stages.back().algorithm += " (epigraph)";
  if (!r.x.empty()) r.x.pop_back();
  return r;
}

// The global stage then the local refine over the continuous variables, for one combination of
// the discrete ones. Returns the last stage's NLopt result; *failed when a stage failed.
int search_combination(const DesignProblem& p, const DesignOptions& o, const SearchBox& box,
                       const std::vector<double>& combo, Tracker& t, SearchState* st, bool* failed,
                       DesignSummary* s) {
  if (box.d == 0) {
    t.at(full_x(p, {}, combo));
    return 1;  // NLOPT_SUCCESS: nothing to search
  }
  auto f = [&](const std::vector<double>& z) { return -t.at(full_x(p, z, combo)).objective_internal; };
  std::vector<detail::Fn> gs;
  for (size_t i = 0; i < p.constraints.size(); ++i)
    gs.push_back([&, i](const std::vector<double>& z) { return t.at(full_x(p, z, combo)).constraints[i].g; });
  std::vector<double> z0(box.d);
  for (size_t i = 0; i < box.d; ++i) z0[i] = 0.5 * (box.lo[i] + box.hi[i]);
  int result = 0;
  if (o.global != GlobalAlgorithm::None) {
    detail::NloptSettings gsets;
    gsets.algorithm = global_nlopt_name(o.global);
    gsets.max_evals = box.global_evals;
    gsets.constraint_tol = o.constraint_tol;
    gsets.population = o.global == GlobalAlgorithm::Isres ? box.population : 0;
    gsets.seeded = true;
    gsets.seed = o.seed;
    const auto r = run_stage(gsets, box, z0, f, gs, "global", t, st, s);
    result = r.result;
    *failed = !r.error.empty() || !r.failure.empty();
  }
  if (st->error.empty() && st->failure.empty() && o.local != LocalAlgorithm::None) {
    const std::vector<double> z1 = local_start(p, t, z0);
    const auto r = wants_epigraph(p, t.at(full_x(p, z1, combo)))
                       ? run_epigraph(p, o, box, z1, combo, gs, t, st, s)
                       : run_stage(local_settings(o, box), box, z1, f, gs, "local", t, st, s);
    result = r.result;
    *failed = !r.error.empty() || !r.failure.empty();
    if (!*failed) t.at(full_x(p, r.x, combo));  // ROUNDOFF_LIMITED keeps its x: consider it
  }
  return result;
}

// Every combination of the discrete variables searched in turn, until one fails.
void search(const DesignProblem& p, const DesignOptions& o, const SearchBox& box, Tracker& t, SearchState* st,
            DesignSummary* s) {
  for (const auto& combo : combinations(p)) {
    t.new_combo();
    int combo_result = 0;
    bool combo_failed = false;
    try {
      combo_result = search_combination(p, o, box, combo, t, st, &combo_failed, s);
    } catch (const std::exception& e) {
      st->error = e.what();
      combo_failed = true;
    }
    // The status belongs to the combination that holds the overall best point.
    const auto& ob = t.overall();
    const auto& cb = t.combo();
    if (cb.have_feasible && ob.have_feasible && cb.feasible.x == ob.feasible.x) {
      st->best_local_result = combo_result;
      st->best_from_failed = combo_failed;
    }
    if (!st->error.empty() || !st->failure.empty()) break;
  }
}

// The answer: the best feasible point evaluated, else the least violating one.
const Evaluation* report_answer(const DesignProblem& p, const DesignOptions& o, const Tracker& t, DesignSummary* s) {
  const auto& ob = t.overall();
  const Evaluation* ans = ob.have_feasible ? &ob.feasible : ob.have_any ? &ob.least_violation : nullptr;
  if (!ans) return nullptr;
  s->x = ans->x;
  s->joint = design::apply(p, ans->x);
  s->objective = ans->objective;
  s->margins = ans->margins;
  for (size_t i = 0; i < p.variables.size(); ++i) {
    const Variable& v = p.variables[i];
    const double z = std::log10(ans->x[i]), l0 = std::log10(v.lo), l1 = std::log10(v.hi);
    const double tol = v.discrete() ? 0.0 : 1e-6 * (l1 - l0) + 1e-9;
    s->at_bound.push_back(v.lo == v.hi ? 0 : z <= l0 + tol ? -1 : z >= l1 - tol ? 1 : 0);
  }
  for (size_t i = 0; i < ans->constraints.size(); ++i) {
    const auto& c = ans->constraints[i];
    ConstraintReport r;
    r.name = c.name;
    r.value = c.value;
    r.bound = c.bound;
    r.sense = c.sense;
    r.active = active(c, o.active_tol);
    r.satisfied = c.exists && (c.sense.size() == 1 ? c.g < 0.0 : c.g <= 0.0);
    r.best_value = t.best_value()[i];
    s->constraints.push_back(r);
  }
  return ans;
}

// Name the constraint that no evaluated point met; else the worst one at the least violation.
std::string infeasible_message(const DesignProblem& p, const Tracker& t, const Evaluation* ans,
                               const DesignSummary& s) {
  std::string which;
  for (size_t i = 0; i < p.constraints.size(); ++i)
    if (t.best_g()[i] > 0.0 || (s.constraints[i].sense.size() == 1 && t.best_g()[i] >= 0.0)) {
      const auto& c = s.constraints[i];
      if (!which.empty()) which += "; ";
      which += "'" + c.name + "' (" + c.sense + " " + fmt(c.bound) + ") cannot be met: best value reached " +
               fmt(c.best_value);
    }
  if (which.empty() && ans) {
    size_t worst = 0;
    for (size_t i = 0; i < ans->constraints.size(); ++i)
      if (ans->constraints[i].g > ans->constraints[worst].g) worst = i;
    const auto& c = s.constraints[worst];
    which = "each constraint can be met alone but not together; at the least-violating point '" + c.name + "' (" +
            c.sense + " " + fmt(c.bound) + ") is " + fmt(c.value);
  }
  return "no feasible design in the box after " + std::to_string(s.evaluations) + " evaluations: " + which;
}

void set_status(const DesignProblem& p, const Tracker& t, const SearchState& st, const Evaluation* ans,
                DesignSummary* s) {
  if (!st.error.empty()) {
    s->status = DesignStatus::ObjectiveError;
    s->message = "the model failed inside the objective: " + st.error;
  } else if (!st.failure.empty()) {
    s->status = DesignStatus::Failed;
    s->message = st.failure;
  } else if (!t.overall().have_feasible) {
    s->status = DesignStatus::Infeasible;
    s->message = infeasible_message(p, t, ans, *s);
  } else if (st.best_from_failed) {
    s->status = DesignStatus::Failed;
    s->message = "a stage failed; the best feasible point found is reported";
  } else {
    switch (st.best_local_result) {
      case 5: s->status = DesignStatus::MaxEvaluations; s->message = "an evaluation budget ran out (NLOPT_MAXEVAL_REACHED); best feasible point reported"; break;
      case -4: s->status = DesignStatus::RoundoffLimited; s->message = "NLOPT_ROUNDOFF_LIMITED: roundoff limited; x kept (NLopt: typically a useful result)"; break;
      default:
        s->status = DesignStatus::Converged;
        s->message = std::string("the last stage met its stopping rule (") + detail::nlopt_result_name(st.best_local_result) + ")";
    }
  }
}

}  // namespace

DesignSummary optimize(const DesignProblem& problem, const DesignOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const DesignProblem p = with_fixed_axes_enumerated(problem);
  DesignSummary s;
  s.name = p.name;
  s.objective_name = to_string(p.objective);
  for (const auto& v : p.variables) s.variable_names.push_back(v.name);
  std::string err;
  if (!p.IsValid(&err) || !o.IsValid(&err)) {
    s.status = DesignStatus::Failed;
    s.message = "invalid design problem: " + err;
    return s;
  }
  record_start_design(p, &s);
  const SearchBox box = search_box(p, o);
  Tracker t(p);
  SearchState st;
  search(p, o, box, t, &st, &s);
  s.evaluations = t.evaluations();
  const Evaluation* ans = report_answer(p, o, t, &s);
  set_status(p, t, st, ans, &s);
  s.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (o.verify_grid > 0) s.grid = verify_grid(p, o.verify_grid, o.active_tol);
  return s;
}

std::string DesignSummary::BriefReport() const {
  std::string r = "design " + name + ": " + to_string(status);
  for (size_t i = 0; i < x.size(); ++i) r += ", " + variable_names[i] + " = " + fmt(x[i], 8);
  r += ", " + objective_name + " = " + fmt(objective, 8) + " (" + std::to_string(evaluations) + " evaluations)";
  return r;
}

std::string DesignSummary::FullReport() const {
  std::string r = BriefReport() + "\n  " + message + "\n";
  for (const auto& c : constraints)
    r += "  " + c.name + ": " + fmt(c.value, 8) + " " + c.sense + " " + fmt(c.bound) + (c.active ? " (active)" : "") +
         (c.satisfied ? "" : " VIOLATED") + "\n";
  for (const auto& st : stages)
    r += "  stage " + st.algorithm + ": " + st.nlopt_result_name + " (" + std::to_string(st.nlopt_result) + "), " +
         std::to_string(st.evaluations) + " evaluations\n";
  r += "  wall time " + fmt(wall_time_s * 1e3, 3) + " ms\n";
  return r;
}

}  // namespace jointdyn::design
