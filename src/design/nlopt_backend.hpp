// jointdyn/design/nlopt_backend.hpp: INTERNAL to design. The only place NLopt is used: plain
// settings in, result code and x out. Exceptions thrown by the objective or a constraint are
// caught in the callback, the first message is kept and the run is stopped with force_stop.
#pragma once
#include <functional>
#include <string>
#include <vector>

namespace jointdyn::design::detail {

struct NloptSettings {
  std::string algorithm = "LN_COBYLA";  //!< GN_ISRES, GN_ORIG_DIRECT_L, LN_COBYLA, LD_SLSQP
  int max_evals = 100;                  //!< NLopt's maxeval (function calls of the objective)
  double xtol_abs = 0.0;                //!< per coordinate (here: log10 units)
  double ftol_rel = 0.0;
  double constraint_tol = 0.0;
  int population = 0;                   //!< ISRES population (0 = NLopt's default)
  bool seeded = false;
  unsigned long seed = 0;               //!< nlopt_srand(seed) when seeded
  double fd_step = 1e-7;                //!< central-difference step for LD_* gradients (x units)
  double initial_step = 0.0;            //!< > 0: local algorithms' first step, every coordinate
};

struct NloptOutcome {
  int result = 0;             //!< nlopt_result
  std::string result_name;    //!< "NLOPT_XTOL_REACHED", ...
  std::vector<double> x;      //!< NLopt's final x (kept for ROUNDOFF_LIMITED and forced stops)
  double f = 0.0;
  std::string error;          //!< first exception message from a callback (then result = FORCED_STOP)
  std::string failure;        //!< NLopt's own failure (invalid settings, out of memory), with its message
};

//! Minimise f over the box [lo, hi] subject to g_i(x) <= 0, from x0.
using Fn = std::function<double(const std::vector<double>& x)>;
NloptOutcome run_nlopt(const NloptSettings& s, const std::vector<double>& lo, const std::vector<double>& hi,
                       const std::vector<double>& x0, const Fn& f, const std::vector<Fn>& g);

//! "NLOPT_XTOL_REACHED" for 4, and so on.
const char* nlopt_result_name(int result);

}  // namespace jointdyn::design::detail
