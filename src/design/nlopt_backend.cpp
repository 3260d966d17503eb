// jointdyn/design/nlopt_backend.cpp: NLopt 2.7 through its C API (nlopt.h), so that no NLopt
// exception crosses our code: the C++ wrapper's optimize() throws on negative results (2.7 has
// no set_exceptions_enabled) and a forced stop would lose our message.
#include "design/nlopt_backend.hpp"

#include <nlopt.h>

#include <algorithm>
#include <exception>
#include <memory>

namespace jointdyn::design::detail {
namespace {

struct Context {
  nlopt_opt opt = nullptr;
  const Fn* fn = nullptr;
  const std::vector<double>* lo = nullptr;
  const std::vector<double>* hi = nullptr;
  double fd_step = 1e-7;
  std::string* error = nullptr;
};

double call(Context* c, unsigned n, const double* x, double* grad) {
  if (!c->error->empty()) return 0.0;  // already stopping
  try {
    std::vector<double> v(x, x + n);
    const double f0 = (*c->fn)(v);
    if (grad) {
      // Central differences, one-sided at a bound.
      for (unsigned i = 0; i < n; ++i) {
        const double h = c->fd_step * std::max(1.0, std::abs(x[i]));
        const double up = std::min(x[i] + h, (*c->hi)[i]), dn = std::max(x[i] - h, (*c->lo)[i]);
        std::vector<double> a = v, b = v;
        a[i] = up;
        b[i] = dn;
        const double fa = (up == x[i]) ? f0 : (*c->fn)(a);
        const double fb = (dn == x[i]) ? f0 : (*c->fn)(b);
        grad[i] = (up > dn) ? (fa - fb) / (up - dn) : 0.0;
      }
    }
    return f0;
  } catch (const std::exception& e) {
    *c->error = e.what();
  } catch (...) {
    *c->error = "unknown exception in the objective";
  }
  if (c->error->empty()) *c->error = "exception in the objective";
  nlopt_force_stop(c->opt);
  return 0.0;
}

double trampoline(unsigned n, const double* x, double* grad, void* data) {
  return call(static_cast<Context*>(data), n, x, grad);
}

bool algorithm_of(const std::string& name, nlopt_algorithm* a) {
  if (name == "GN_ISRES") *a = NLOPT_GN_ISRES;
  else if (name == "GN_ORIG_DIRECT_L") *a = NLOPT_GN_ORIG_DIRECT_L;
  else if (name == "LN_COBYLA") *a = NLOPT_LN_COBYLA;
  else if (name == "LD_SLSQP") *a = NLOPT_LD_SLSQP;
  else return false;
  return true;
}
}  // namespace

const char* nlopt_result_name(int r) {
  switch (r) {
    case NLOPT_FAILURE: return "NLOPT_FAILURE";
    case NLOPT_INVALID_ARGS: return "NLOPT_INVALID_ARGS";
    case NLOPT_OUT_OF_MEMORY: return "NLOPT_OUT_OF_MEMORY";
    case NLOPT_ROUNDOFF_LIMITED: return "NLOPT_ROUNDOFF_LIMITED";
    case NLOPT_FORCED_STOP: return "NLOPT_FORCED_STOP";
    case NLOPT_SUCCESS: return "NLOPT_SUCCESS";
    case NLOPT_STOPVAL_REACHED: return "NLOPT_STOPVAL_REACHED";
    case NLOPT_FTOL_REACHED: return "NLOPT_FTOL_REACHED";
    case NLOPT_XTOL_REACHED: return "NLOPT_XTOL_REACHED";
    case NLOPT_MAXEVAL_REACHED: return "NLOPT_MAXEVAL_REACHED";
    case NLOPT_MAXTIME_REACHED: return "NLOPT_MAXTIME_REACHED";
    default: return "NLOPT_UNKNOWN";
  }
}

NloptOutcome run_nlopt(const NloptSettings& s, const std::vector<double>& lo, const std::vector<double>& hi,
                       const std::vector<double>& x0, const Fn& f, const std::vector<Fn>& g) {
  NloptOutcome out;
  out.x = x0;
  nlopt_algorithm alg;
  if (!algorithm_of(s.algorithm, &alg)) {
    out.result = NLOPT_INVALID_ARGS;
    out.result_name = nlopt_result_name(out.result);
    out.failure = "unknown NLopt algorithm '" + s.algorithm + "'";
    return out;
  }
  const unsigned n = static_cast<unsigned>(x0.size());
  std::unique_ptr<nlopt_opt_s, decltype(&nlopt_destroy)> opt(nlopt_create(alg, n), &nlopt_destroy);
  if (!opt) {
    out.result = NLOPT_OUT_OF_MEMORY;
    out.result_name = nlopt_result_name(out.result);
    out.failure = "nlopt_create failed";
    return out;
  }
  nlopt_opt o = opt.get();
  std::vector<Context> ctx(1 + g.size());
  for (size_t i = 0; i < ctx.size(); ++i) {
    ctx[i].opt = o;
    ctx[i].fn = i == 0 ? &f : &g[i - 1];
    ctx[i].lo = &lo;
    ctx[i].hi = &hi;
    ctx[i].fd_step = s.fd_step;
    ctx[i].error = &out.error;
  }
  int r = nlopt_set_lower_bounds(o, lo.data());
  if (r > 0) r = nlopt_set_upper_bounds(o, hi.data());
  if (r > 0) r = nlopt_set_min_objective(o, trampoline, &ctx[0]);
  for (size_t i = 0; i < g.size() && r > 0; ++i)
    r = nlopt_add_inequality_constraint(o, trampoline, &ctx[i + 1], s.constraint_tol);
  if (r > 0 && s.max_evals > 0) r = nlopt_set_maxeval(o, s.max_evals);
  if (r > 0 && s.xtol_abs > 0.0) r = nlopt_set_xtol_abs1(o, s.xtol_abs);
  if (r > 0 && s.ftol_rel > 0.0) r = nlopt_set_ftol_rel(o, s.ftol_rel);
  if (r > 0 && s.initial_step > 0.0) {
    const std::vector<double> dx(n, s.initial_step);
    r = nlopt_set_initial_step(o, dx.data());
  }
  if (r > 0 && s.population > 0) r = nlopt_set_population(o, static_cast<unsigned>(s.population));
  if (r <= 0) {
    out.result = r;
    out.result_name = nlopt_result_name(r);
    const char* m = nlopt_get_errmsg(o);
    out.failure = std::string("NLopt rejected the settings") + (m && *m ? std::string(": ") + m : std::string());
    return out;
  }
  if (s.seeded) nlopt_srand(s.seed);
  std::vector<double> x = x0;
  for (size_t i = 0; i < x.size(); ++i) x[i] = std::min(std::max(x[i], lo[i]), hi[i]);
  double fx = 0.0;
  r = nlopt_optimize(o, x.data(), &fx);
  out.result = r;
  out.result_name = nlopt_result_name(r);
  out.x = x;
  out.f = fx;
  if (r < 0 && r != NLOPT_FORCED_STOP && r != NLOPT_ROUNDOFF_LIMITED) {
    const char* m = nlopt_get_errmsg(o);
    out.failure = s.algorithm + " returned " + out.result_name + (m && *m ? std::string(": ") + m : std::string());
  }
  return out;
}

}  // namespace jointdyn::design::detail
